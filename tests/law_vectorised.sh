#!/usr/bin/env bash
# The batch contact laws' loops (core/contact/BatchLaw.inc: pairs and walls) must vectorise in every variant and every
# instance. GCC gives up vectorising silently on a construct it does not support (a bool summed into an int64 does,
# for SSE2), and the law then runs scalar: the same bits, so no other test notices.
# Usage: law_vectorised.sh CXX SOURCE_DIR SSE2_FLAGS AVX2_FLAGS AVX512_FLAGS (flags as CMake lists)
set -eu
cxx=$1 src=$2
shift 2
loop=$(( $(grep -n 'const double rs = b.ri\[c\] + b.rj\[c\];' "$src/core/contact/BatchLaw.inc" | cut -d: -f1) - 1 )) # its line
# the loop is a template instantiated once per parameter kind, damping and recording (the dispatcher's calls):
# each instance must be vectorised
instances=$(grep -oE 'lawLoop<([^<>]|<[^<>]*>)*>\(b' "$src/core/contact/BatchLaw.inc" | sort -u | wc -l)
# the walls' loop likewise (per parameter kind and damping)
wallLoop=$(( $(grep -n 'const double overlap = b.overlap\[c\];' "$src/core/contact/BatchLaw.inc" | cut -d: -f1) - 1 ))
wallInstances=$(grep -oE 'wallLoop<([^<>]|<[^<>]*>)*>\(b' "$src/core/contact/BatchLaw.inc" | sort -u | wc -l)
status=0
# the fixed-point conversion's portable loop (the last 'for (; c < n; ++c)'): vectorised by AVX-512 (vcvttpd2qq)
convert=$(grep -n '    for (; c < n; ++c) {' "$src/core/contact/BatchLaw.inc" | tail -1 | cut -d: -f1)
for variant in "Sse2:16:$1" "Avx2:32:$2" "Avx512:64:$3"; do
    name=${variant%%:*} rest=${variant#*:}
    width=${rest%%:*} flags=${rest#*:} # the variant's vector width in bytes (an epilogue may use a narrower one)
    report=$("$cxx" -std=c++20 -O3 -DNDEBUG -fno-math-errno -fno-trapping-math ${flags//;/ } -I"$src" -S -o /dev/null \
        -fopt-info-vec-optimized "$src/core/engine/simd/InstructionSet$name.cc" 2>&1)
    n=$(grep -c "BatchLaw.inc:$loop:.*loop vectorized using $width byte vectors" <<< "$report" || true)
    echo "$name: the law's loop (BatchLaw.inc:$loop) vectorised with $width-byte vectors $n times, $instances instances"
    if [ "$n" -lt "$instances" ]; then
        echo "error: the $name contact law's loop (BatchLaw.inc:$loop) is vectorised $n times for $instances instances" >&2
        status=1
    fi
    w=$(grep -c "BatchLaw.inc:$wallLoop:.*loop vectorized using $width byte vectors" <<< "$report" || true)
    echo "$name: the walls' loop (BatchLaw.inc:$wallLoop) vectorised with $width-byte vectors $w times, $wallInstances instances"
    if [ "$w" -lt "$wallInstances" ]; then
        echo "error: the $name walls' loop (BatchLaw.inc:$wallLoop) is vectorised $w times for $wallInstances instances" >&2
        status=1
    fi
    if [ "$name" = Avx512 ]; then
        m=$(grep -c "BatchLaw.inc:$convert:.*loop vectorized using $width byte vectors" <<< "$report" || true)
        echo "$name: the fixed-point conversion (BatchLaw.inc:$convert) vectorised $m times"
        if [ "$m" -lt 1 ]; then
            echo "error: the $name fixed-point conversion (BatchLaw.inc:$convert) is not vectorised" >&2
            status=1
        fi
    fi
done
exit $status
