// SPDX-License-Identifier: MIT
#include "core/io/OutputFiles.h"

#include "core/DPMBase.h"
#include "core/io/FormatG10.h"
#include "core/io/TextIO.h"

#include <charconv>
#include <cstring>

namespace dpm {

void writeDataFrame(const DPMBase& s, File& f) {
    const auto& P = s.particleHandler;
    const Vec3D min = s.getMin(), max = s.getMax();
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "{} {:.10g} {} {} {} {} {} {}\n", P.getNumberOfObjects(), s.getTime(), min.X,
                   min.Y, min.Z, max.X, max.Y, max.Z);
    for (const SphericalParticle* p : P) {
        const std::size_t k = P.slotOfId[p->getId()];
        fmt::format_to(std::back_inserter(b), "{} {} {} {:.10g} {:.10g} {:.10g} {} 0 0 0 {:.10g} {:.10g} {:.10g} {}\n",
                       exact(P.x[k].X), exact(P.x[k].Y), exact(P.x[k].Z), P.v[k].X, P.v[k].Y, P.v[k].Z, exact(P.r[k]),
                       P.w[k].X, P.w[k].Y, P.w[k].Z, s.getInfo(*p));
    }
    f.write(b.data(), b.size());
    f.endFrame(s.getNumberOfTimeSteps());
}

void FstatWriter::write(const DPMBase& s, File& f, bool wallsOnly) {
    const auto& P = s.particleHandler;
    const Vec3D min = s.getMin(), max = s.getMax();
    const double time = s.getTime();
    fmt::memory_buffer b;
    fmt::format_to(std::back_inserter(b), "# {:.10g} 1\n# {} {} {} {} {} {}\n# {} {} 0 0 0 0\n", time, min.X, min.Y,
                   min.Z, max.X, max.Y, max.Z, P.getSmallestRadius(), P.getLargestRadius());
    f.write(b.data(), b.size());
    // each line: "{:.10g} {} {} " and 13 x "{:.10g}", written by formatG10 (the same characters as fmt, faster)
    char timeText[32];
    const std::size_t timeLength = static_cast<std::size_t>(formatG10(timeText, time) - timeText);
    auto line = [&](fmt::memory_buffer& into, unsigned i, int j, const Vec3D& c, double overlap, double dt, double fn,
                    const Vec3D& ft, const Vec3D& n) {
        const double ftl = ft.getLength();
        const Vec3D t = ftl > 0 ? ft / ftl : Vec3D{};
        char b[512]; // 2 integers and 14 numbers of at most 24 characters
        char* p = b;
        std::memcpy(p, timeText, timeLength);
        p += timeLength;
        *p++ = ' ';
        p = std::to_chars(p, p + 16, i).ptr;
        *p++ = ' ';
        p = std::to_chars(p, p + 16, j).ptr;
        for (double x : {c.X, c.Y, c.Z, overlap, dt, fn, ftl, n.X, n.Y, n.Z, t.X, t.Y, t.Z}) {
            *p++ = ' ';
            p = formatG10(p, x);
        }
        *p++ = '\n';
        into.append(b, p);
    };
    // the contacts in file order: the pairs' records, then each wall's contacts; formatted in blocks on the threads
    // and written in block order, the same text for any number of threads
    static const std::vector<PairRecord> none;
    const std::vector<PairRecord>& pairs = wallsOnly ? none : s.getPairRecords();
    std::vector<Interaction>& walls = walls_;
    walls.clear();
    for (const BaseWall* w : s.wallHandler)
        for (const Interaction& c : w->getInteractions()) walls.push_back(c);
    auto format = [&](int t, std::size_t from, std::size_t to) {
        fmt::memory_buffer& out = text_[t];
        out.clear();
        for (std::size_t u = from; u < to; ++u) {
            if (u < pairs.size()) {
                const PairRecord& r = pairs[u];
                const Interaction c = s.makePairInteraction(r);
                const double dt = -r.spring.getLength(); // MercuryDPM's sign: minus the spring's length
                if (!c.getP()->isFixed())
                    line(out, r.idP, static_cast<int>(r.idI), c.getContactPoint(), c.getOverlap(), dt, r.fn, r.ft,
                         c.getNormal());
                if (!static_cast<const SphericalParticle*>(c.getI())->isFixed())
                    line(out, r.idI, static_cast<int>(r.idP), c.getContactPoint(), c.getOverlap(), dt, r.fn, -r.ft,
                         -c.getNormal());
            } else {
                const Interaction& c = walls[u - pairs.size()];
                line(out, c.getP()->getId(), -1 - c.getWallIndex(), c.getContactPoint(), c.getOverlap(),
                     -c.getTangentialOverlap().getLength(), c.getNormalForce(), c.getTangentialForce(), -c.getNormal());
            }
        }
    };
    const std::size_t units = pairs.size() + walls.size();
    const int T = units >= 512 ? std::max(1, s.getThreads().active()) : 1;
    while (static_cast<int>(text_.size()) < T) text_.emplace_back();
    s.getThreads().inEqualBlocks(units, T, format);
    for (int t = 0; t < T; ++t) f.write(text_[t].data(), text_[t].size());
    f.endFrame(s.getNumberOfTimeSteps());
}

} // namespace dpm
