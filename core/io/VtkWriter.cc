// SPDX-License-Identifier: MIT
#include "core/io/VtkWriter.h"

#include "core/DPMBase.h"
#include "core/io/File.h"
#include "core/io/FormatG10.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

namespace dpm {

std::vector<Vec3D> clipPlaneToBox(const Vec3D& n, const Vec3D& p, const Vec3D& lo, const Vec3D& hi) {
    // intersect the plane with the 12 box edges
    std::vector<Vec3D> pts;
    const Vec3D c[8] = {{lo.X, lo.Y, lo.Z}, {hi.X, lo.Y, lo.Z}, {lo.X, hi.Y, lo.Z}, {hi.X, hi.Y, lo.Z},
                        {lo.X, lo.Y, hi.Z}, {hi.X, lo.Y, hi.Z}, {lo.X, hi.Y, hi.Z}, {hi.X, hi.Y, hi.Z}};
    const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3}, {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
    for (const auto& e : edges) {
        const double da = Vec3D::dot(n, c[e[0]] - p), db = Vec3D::dot(n, c[e[1]] - p);
        if ((da <= 0 && db >= 0) || (da >= 0 && db <= 0)) {
            const double t = da == db ? 0.0 : da / (da - db);
            pts.push_back(c[e[0]] + (c[e[1]] - c[e[0]]) * t);
        }
    }
    // remove duplicates (plane through a corner) and order by angle around the centroid
    std::vector<Vec3D> u;
    for (const auto& q : pts)
        if (std::none_of(u.begin(), u.end(), [&](const Vec3D& r) { return (r - q).getLength() < 1e-12; })) u.push_back(q);
    if (u.size() < 3) return {};
    Vec3D mid;
    for (const auto& q : u) mid += q / static_cast<double>(u.size());
    const Vec3D a = (u[0] - mid).getUnitVector();
    const Vec3D b = Vec3D::cross(n.getUnitVector(), a);
    std::sort(u.begin(), u.end(), [&](const Vec3D& x, const Vec3D& y) {
        return std::atan2(Vec3D::dot(x - mid, b), Vec3D::dot(x - mid, a)) <
               std::atan2(Vec3D::dot(y - mid, b), Vec3D::dot(y - mid, a));
    });
    return u;
}

namespace {
using Buf = fmt::memory_buffer;
void header(Buf& b, std::size_t points, std::size_t cells, double time) {
    fmt::format_to(std::back_inserter(b),
                   "<?xml version=\"1.0\"?>\n<!-- time {} -->\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" "
                   "byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n",
                   time, points, cells);
}
void points(Buf& b, const std::vector<Vec3D>& x) {
    fmt::format_to(std::back_inserter(b), "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
    for (const auto& q : x) fmt::format_to(std::back_inserter(b), "{} {} {}\n", q.X, q.Y, q.Z);
    fmt::format_to(std::back_inserter(b), "</DataArray>\n</Points>\n");
}
void vectorArray(Buf& b, const char* name, const std::vector<Vec3D>& v) {
    fmt::format_to(std::back_inserter(b), "<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" format=\"ascii\">\n", name);
    for (const auto& q : v) fmt::format_to(std::back_inserter(b), "{:.8g} {:.8g} {:.8g}\n", q.X, q.Y, q.Z);
    fmt::format_to(std::back_inserter(b), "</DataArray>\n");
}
void scalarArray(Buf& b, const char* name, const std::vector<double>& v) {
    fmt::format_to(std::back_inserter(b), "<DataArray type=\"Float64\" Name=\"{}\" format=\"ascii\">\n", name);
    for (double q : v) {
        char t[32];
        char* e = formatG10(t, q); // fmt's "{:.10g}", faster
        *e++ = '\n';
        b.append(t, e);
    }
    fmt::format_to(std::back_inserter(b), "</DataArray>\n");
}
/// Vertex cells, one per point.
void vertexCells(Buf& b, std::size_t n) {
    auto o = std::back_inserter(b);
    fmt::format_to(o, "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i) fmt::format_to(o, "{}\n", i);
    fmt::format_to(o, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i) fmt::format_to(o, "{}\n", i + 1);
    fmt::format_to(o, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
    for (std::size_t i = 0; i < n; ++i) fmt::format_to(o, "1\n");
    fmt::format_to(o, "</DataArray>\n</Cells>\n");
}
void footer(Buf& b) { fmt::format_to(std::back_inserter(b), "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n"); }
std::string fileName(const std::string& base, const char* family, unsigned n) {
    return fmt::format("{}{}_{}.vtu", base, family, n);
}
void writePvd(const std::string& base, const char* family, const std::vector<std::pair<double, unsigned>>& frames) {
    std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
    const std::string stem = std::filesystem::path(base).filename().string();
    for (const auto& [t, n] : frames)
        s += fmt::format("<DataSet timestep=\"{}\" file=\"{}{}_{}.vtu\"/>\n", t, stem, family, n);
    s += "</Collection>\n</VTKFile>\n";
    writeFileAtomically(fmt::format("{}{}.pvd", base, family), s);
}
} // namespace

void VtkWriter::write(const DPMBase& sim, unsigned counter) {
    const double time = sim.getTime();
    const auto& P = sim.particleHandler;
    {   // particles
        std::vector<Vec3D> x, v, w;
        std::vector<double> r, id, sp;
        for (const SphericalParticle* p : P) {
            x.push_back(p->getPosition());
            v.push_back(p->getVelocity());
            w.push_back(p->getAngularVelocity());
            r.push_back(p->getRadius());
            id.push_back(p->getId());
            sp.push_back(p->getSpeciesIndex());
        }
        Buf b;
        header(b, x.size(), x.size(), time);
        points(b, x);
        vertexCells(b, x.size());
        fmt::format_to(std::back_inserter(b), "<PointData Scalars=\"Radius\" Vectors=\"Velocity\">\n");
        scalarArray(b, "Radius", r);
        vectorArray(b, "Velocity", v);
        vectorArray(b, "AngularVelocity", w);
        scalarArray(b, "Id", id);
        scalarArray(b, "speciesType", sp);
        fmt::format_to(std::back_inserter(b), "</PointData>\n");
        footer(b);
        writeFileAtomically(fileName(base_, "Particle", counter), std::string(b.data(), b.size()));
    }
    {   // walls: each plane clipped to the domain box, widened by 5 % so that walls on its faces (or moved slightly
        // outside) still show
        const Vec3D margin = (sim.getMax() - sim.getMin()) * 0.05;
        const Vec3D lo = sim.getMin() - margin, hi = sim.getMax() + margin;
        std::vector<Vec3D> x;
        std::vector<std::vector<std::size_t>> polys;
        std::vector<double> index, force;
        for (const BaseWall* wall : sim.wallHandler) {
            const Plane pl = wall->getPlane();
            auto corners = clipPlaneToBox(pl.normal, pl.point, lo, hi);
            if (corners.empty()) continue;
            std::vector<std::size_t> poly;
            for (const auto& c : corners) {
                poly.push_back(x.size());
                x.push_back(c);
            }
            polys.push_back(poly);
            index.push_back(wall->getIndex());
            force.push_back(wall->getNormalForce());
        }
        Buf b;
        auto o = std::back_inserter(b);
        header(b, x.size(), polys.size(), time);
        points(b, x);
        fmt::format_to(o, "<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
        for (const auto& poly : polys) fmt::format_to(o, "{}\n", fmt::join(poly, " "));
        fmt::format_to(o, "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
        std::size_t off = 0;
        for (const auto& poly : polys) fmt::format_to(o, "{}\n", off += poly.size());
        fmt::format_to(o, "</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
        for (std::size_t i = 0; i < polys.size(); ++i) fmt::format_to(o, "7\n");
        fmt::format_to(o, "</DataArray>\n</Cells>\n<CellData>\n");
        scalarArray(b, "WallIndex", index);
        scalarArray(b, "NormalForce", force);
        fmt::format_to(o, "</CellData>\n");
        footer(b);
        writeFileAtomically(fileName(base_, "Wall", counter), std::string(b.data(), b.size()));
    }
    {   // contacts
        std::vector<Vec3D> x, f, n;
        std::vector<double> fn, overlap;
        for (const Interaction& c : sim.interactionHandler.getInteractions()) {
            x.push_back(c.getContactPoint());
            f.push_back(c.getForce());
            n.push_back(c.getNormal());
            fn.push_back(c.getNormalForce());
            overlap.push_back(c.getOverlap());
        }
        Buf b;
        header(b, x.size(), x.size(), time);
        points(b, x);
        vertexCells(b, x.size());
        fmt::format_to(std::back_inserter(b), "<PointData Vectors=\"Force\">\n");
        vectorArray(b, "Force", f);
        scalarArray(b, "NormalForce", fn);
        scalarArray(b, "Overlap", overlap);
        vectorArray(b, "Normal", n);
        fmt::format_to(std::back_inserter(b), "</PointData>\n");
        footer(b);
        writeFileAtomically(fileName(base_, "Interaction", counter), std::string(b.data(), b.size()));
    }
    frames_.push_back({time, counter});
    for (const char* fam : {"Particle", "Wall", "Interaction"}) writePvd(base_, fam, frames_);
}

} // namespace dpm
