#!/usr/bin/env bash
# The batch contact laws' loops (core/simd/PairLaw.inc: pairs and walls) must vectorise in every variant and every
# instance. GCC gives up vectorising silently on a construct it does not support (a bool summed into an int64 did,
# for SSE2, in an earlier version of the law), and the law then runs scalar: the same bits, so no other test notices.
# Usage: law_vectorised.sh CXX SOURCE_DIR SSE2_FLAGS AVX2_FLAGS AVX512_FLAGS (flags as CMake lists)
set -eu
cxx=$1 src=$2
shift 2
loop=$(( $(grep -n 'const double rs = b.ri\[c\] + b.rj\[c\];' "$src/core/simd/PairLaw.inc" | cut -d: -f1) - 1 )) # its line
# the loop is a template instantiated once per parameter kind, damping and recording (the dispatcher's calls):
# each instance must be vectorised
instances=$(grep -oE 'lawLoop<([^<>]|<[^<>]*>)*>\(b' "$src/core/simd/PairLaw.inc" | sort -u | wc -l)
# the walls' loop likewise (per parameter kind and damping)
wallLoop=$(( $(grep -n 'const double overlap = b.overlap\[c\];' "$src/core/simd/PairLaw.inc" | cut -d: -f1) - 1 ))
wallInstances=$(grep -oE 'wallLoop<([^<>]|<[^<>]*>)*>\(b' "$src/core/simd/PairLaw.inc" | sort -u | wc -l)
status=0
# the fixed-point conversion's portable loop (the last 'for (; c < n; ++c)'): vectorised by AVX-512 (vcvttpd2qq)
convert=$(grep -n '    for (; c < n; ++c) {' "$src/core/simd/PairLaw.inc" | tail -1 | cut -d: -f1)
for variant in "Sse2:16:$1" "Avx2:32:$2" "Avx512:64:$3"; do
    name=${variant%%:*} rest=${variant#*:}
    width=${rest%%:*} flags=${rest#*:} # the variant's vector width in bytes (an epilogue may use a narrower one)
    report=$("$cxx" -std=c++20 -O3 -DNDEBUG -fno-math-errno -fno-trapping-math ${flags//;/ } -I"$src" -S -o /dev/null \
        -fopt-info-vec-optimized "$src/core/simd/PairLaw$name.cc" 2>&1)
    n=$(grep -c "PairLaw.inc:$loop:.*loop vectorized using $width byte vectors" <<< "$report" || true)
    echo "$name: the law's loop (PairLaw.inc:$loop) vectorised with $width-byte vectors $n times, $instances instances"
    if [ "$n" -lt "$instances" ]; then
        echo "error: the $name contact law's loop (PairLaw.inc:$loop) is vectorised $n times for $instances instances" >&2
        status=1
    fi
    w=$(grep -c "PairLaw.inc:$wallLoop:.*loop vectorized using $width byte vectors" <<< "$report" || true)
    echo "$name: the walls' loop (PairLaw.inc:$wallLoop) vectorised with $width-byte vectors $w times, $wallInstances instances"
    if [ "$w" -lt "$wallInstances" ]; then
        echo "error: the $name walls' loop (PairLaw.inc:$wallLoop) is vectorised $w times for $wallInstances instances" >&2
        status=1
    fi
    if [ "$name" = Avx512 ]; then
        m=$(grep -c "PairLaw.inc:$convert:.*loop vectorized using $width byte vectors" <<< "$report" || true)
        echo "$name: the fixed-point conversion (PairLaw.inc:$convert) vectorised $m times"
        if [ "$m" -lt 1 ]; then
            echo "error: the $name fixed-point conversion (PairLaw.inc:$convert) is not vectorised" >&2
            status=1
        fi
    fi
done
exit $status
