// SPDX-License-Identifier: MIT
#include "Readers.h"

#include "core/Error.h"
#include "core/io/MercuryRestartWriter.h"
#include "core/io/TextIO.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cmath>
#include <fstream>

namespace dpm::analysis {

namespace {
std::ifstream open(const std::string& path, const char* what) {
    return openInputFile(path, fmt::format("{} file", what));
}
/// The largest particle count of a .data frame (ids are 32-bit).
constexpr long long maxParticles = INT_MAX;
/// The largest JSON file read [bytes] (a summary is a few kilobytes).
constexpr std::uintmax_t maxJsonBytes = std::uintmax_t(1) << 24;

/// Tokens from..end of a line as finite numbers, each named in an error by its column's name (names[i - from]), or
/// "value <i+1>" past the names.
template <std::size_t N>
std::vector<double> finiteNumbers(const std::vector<std::string>& t, const std::string& where,
                                  const std::array<const char*, N>& names, std::size_t from = 0) {
    std::vector<double> v;
    for (std::size_t i = from; i < t.size(); ++i) {
        const std::size_t k = i - from;
        v.push_back(parseFinite(t[i], where, k < N ? std::string(names[k]) : fmt::format("value {}", i + 1)));
    }
    return v;
}
constexpr std::array<const char*, 7> dataHeader{"time", "xmin", "ymin", "zmin", "xmax", "ymax", "zmax"};
constexpr std::array<const char*, 14> dataColumns{"x",        "y",        "z",  "vx", "vy", "vz", "r",
                                                  "column 8", "column 9", "column 10", "wx", "wy", "wz", "info"};
constexpr std::array<const char*, 5> dataHeader2D{"time", "xmin", "ymin", "xmax", "ymax"};
constexpr std::array<const char*, 8> dataColumns2D{"x", "y", "vx", "vy", "r", "angle", "omega", "info"};
constexpr std::array<const char*, 2> fstatTime{"time", "point marker"};
constexpr std::array<const char*, 6> fstatBox{"xmin", "ymin", "zmin", "xmax", "ymax", "zmax"};
constexpr std::array<const char*, 2> fstatRadii{"rmin", "rmax"};
constexpr std::array<const char*, 13> fstatColumns{"cx", "cy", "cz", "delta", "deltat", "fn", "ft",
                                                   "nx", "ny", "nz", "tx",    "ty",     "tz"};
/// A token that reads as a number (a headerless table's first row).
bool isNumber(const std::string& s) {
    try {
        parseDouble(s, "a column name");
        return true;
    } catch (const Error&) {
        return false;
    }
}
std::string trimmed(std::string s, bool unquote) {
    const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
    while (!s.empty() && blank(s.back())) s.pop_back();
    std::size_t i = 0;
    while (i < s.size() && blank(s[i])) ++i;
    s = s.substr(i);
    if (unquote && s.size() >= 2 && (s.front() == '"' || s.front() == '\'') && s.back() == s.front())
        s = s.substr(1, s.size() - 2);
    return s;
}
/// Fields of one line: split on ',' or ';' if the line has one, else on blanks.
std::vector<std::string> fields(const std::string& line) {
    const char sep = line.find(',') != std::string::npos ? ',' : line.find(';') != std::string::npos ? ';' : 0;
    std::vector<std::string> out;
    if (!sep) {
        for (auto& t : tokenize(line)) out.push_back(trimmed(t, true));
        return out;
    }
    std::size_t b = 0;
    for (;;) {
        const std::size_t e = line.find(sep, b);
        out.push_back(trimmed(line.substr(b, e == std::string::npos ? std::string::npos : e - b), true));
        if (e == std::string::npos) break;
        b = e + 1;
    }
    return out;
}
} // namespace

bool mayBeNaN(const std::string& column) {
    return column == "z_p" || column == "vz_p" || column.rfind("centerOfMass", 0) == 0 || column == "X_COM" ||
           column == "Y_COM" || column == "Z_COM";
}

std::vector<DataFrame> readDataFile(const std::string& path) {
    auto in = open(path, ".data");
    LineReader lines(in, path);
    std::vector<DataFrame> frames;
    std::string line;
    int dims = 0; // of the first frame header: every frame has them
    while (lines.next(line)) {
        auto t = tokenize(line);
        if (t.empty()) continue;
        const std::string where = lines.where();
        const int d = t.size() == 8 ? 3 : t.size() == 6 ? 2 : 0;
        if (d == 0 || (dims != 0 && d != dims))
            fail("{}: expected a frame header {}, found {} values", where,
                 dims == 2   ? "'N time xmin ymin xmax ymax' (2-D, as the first frame)"
                 : dims == 3 ? "'N time xmin ymin zmin xmax ymax zmax' (3-D, as the first frame)"
                             : "'N time xmin ymin zmin xmax ymax zmax' (3-D) or 'N time xmin ymin xmax ymax' (2-D)",
                 t.size());
        dims = d;
        const auto n = parseIntInRange(t[0], where, "N", 0, maxParticles);
        DataFrame f;
        f.dimensions = d;
        if (d == 3) {
            const auto h = finiteNumbers(t, where, dataHeader, 1);
            f.time = h[0];
            f.min = {h[1], h[2], h[3]};
            f.max = {h[4], h[5], h[6]};
        } else {
            const auto h = finiteNumbers(t, where, dataHeader2D, 1);
            f.time = h[0];
            f.min = {h[1], h[2], 0};
            f.max = {h[3], h[4], 0};
        }
        const std::size_t columns = d == 3 ? 14 : 8;
        for (long long k = 0; k < n; ++k) {
            if (!lines.next(line))
                fail("{}: truncated frame at time {} ({} of {} particles)", lines.where(), f.time, k, n);
            auto p = tokenize(line);
            if (p.size() != columns)
                fail("{}: expected {} columns ({}-D frame), found {}", lines.where(), columns, d, p.size());
            if (d == 3) {
                const auto v = finiteNumbers(p, lines.where(), dataColumns);
                if (!(v[6] > 0)) fail("{}: r {} m must be > 0", lines.where(), v[6]);
                f.particles.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[10], v[11], v[12]}, v[6], v[13]});
            } else {
                const auto v = finiteNumbers(p, lines.where(), dataColumns2D);
                if (!(v[4] > 0)) fail("{}: r {} m must be > 0", lines.where(), v[4]);
                f.particles.push_back({{v[0], v[1], 0}, {v[2], v[3], 0}, {0, 0, v[6]}, v[4], v[7]});
            }
        }
        frames.push_back(std::move(f));
    }
    return frames;
}

std::vector<FstatFrame> readFstatFile(const std::string& path) {
    auto in = open(path, ".fstat");
    LineReader lines(in, path);
    std::vector<FstatFrame> frames;
    std::string line;
    int headerLine = 0;
    while (lines.next(line)) {
        auto t = tokenize(line);
        if (t.empty()) continue;
        const std::string where = lines.where();
        if (t[0] == "#") {
            if (headerLine == 0 || headerLine == 3) {
                const auto v = finiteNumbers(t, where, fstatTime, 1);
                frames.emplace_back();
                if (v.empty()) fail("{}: frame header without time", where);
                frames.back().time = v[0];
                // '# time 1': cx cy cz are the contact point; '# time 0': the contact's centre point
                if (v.size() >= 2) {
                    if (v[1] != 0 && v[1] != 1)
                        fail("{}: point marker {} must be 1 (contact point) or 0 (centre point)", where, v[1]);
                    frames.back().centrePoint = v[1] == 0;
                }
                headerLine = 1;
            } else if (headerLine == 1) {
                const auto v = finiteNumbers(t, where, fstatBox, 1);
                if (v.size() >= 6) {
                    frames.back().min = {v[0], v[1], v[2]};
                    frames.back().max = {v[3], v[4], v[5]};
                }
                headerLine = 2;
            } else if (t.size() >= 3 && t[1] == "nan" && t[2] == "nan") {
                // MercuryDPM's radii of a system without particles
                frames.back().rMin = frames.back().rMax = std::nan("");
                finiteNumbers(t, where, fstatRadii, 3);
                headerLine = 3;
            } else {
                const auto v = finiteNumbers(t, where, fstatRadii, 1);
                if (v.size() >= 2) {
                    if (!(v[0] >= 0 && v[1] >= v[0]))
                        fail("{}: rmin {} m and rmax {} m must satisfy 0 <= rmin <= rmax", where, v[0], v[1]);
                    frames.back().rMin = v[0];
                    frames.back().rMax = v[1];
                }
                headerLine = 3;
            }
            continue;
        }
        if (frames.empty()) fail("{}: contact line before the first frame header", where);
        headerLine = 3;
        if (t.size() != 16) fail("{}: expected 16 columns, found {}", where, t.size());
        FstatContact c;
        c.time = parseFinite(t[0], where, "time");
        // i a particle, j a particle or (negative) the wall -1-j
        c.i = static_cast<int>(parseIntInRange(t[1], where, "i", 0, INT_MAX));
        c.j = static_cast<int>(parseIntInRange(t[2], where, "j", INT_MIN, INT_MAX));
        if (c.i == c.j) fail("{}: i {} and j {}: a particle in contact with itself", where, c.i, c.j);
        const auto v = finiteNumbers(t, where, fstatColumns, 3);
        c.contactPoint = {v[0], v[1], v[2]};
        c.overlap = v[3];
        c.tangentialOverlap = std::abs(v[4]); // MercuryDPM writes it with either sign
        c.normalForce = v[5];
        c.tangentialForce = v[6];
        c.normal = {v[7], v[8], v[9]};
        c.tangent = {v[10], v[11], v[12]};
        frames.back().contacts.push_back(c);
    }
    return frames;
}

double wallNormalForce(const FstatFrame& f, int wallIndex, bool compressiveOnly) {
    double s = 0;
    for (const auto& c : f.contacts)
        if (c.j == -1 - wallIndex) s += compressiveOnly ? std::max(c.normalForce, 0.0) : c.normalForce;
    return s;
}

std::size_t Table::column(const std::string& name) const {
    auto it = std::find(columns.begin(), columns.end(), name);
    if (it == columns.end()) fail("{}: no column '{}'", source, name);
    return static_cast<std::size_t>(it - columns.begin());
}

std::vector<double> Table::get(const std::string& name) const {
    const std::size_t c = column(name);
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows) v.push_back(r.at(c));
    return v;
}

Table readTable(const std::string& path, TableSyntax syntax) {
    auto in = open(path, "table");
    LineReader lines(in, path);
    Table t;
    t.source = path;
    std::string line;
    while (lines.next(line)) {
        const auto f = syntax == TableSyntax::Blanks ? tokenize(line) : fields(trimmed(line, false));
        if (f.empty() || f[0].empty() || f[0][0] == '#') continue;
        const std::string where = lines.where();
        if (t.columns.empty()) {
            if (std::all_of(f.begin(), f.end(), isNumber))
                fail("{}: expected a header line of column names, found {} numbers (a table without a header)", where,
                     f.size());
            for (std::size_t c = 0; c < f.size(); ++c)
                if (std::find(f.begin(), f.begin() + c, f[c]) != f.begin() + c)
                    fail("{}: column '{}' is named twice", where, printable(f[c]));
            t.columns = f;
            continue;
        }
        if (f.size() != t.columns.size()) fail("{}: {} values for {} columns", where, f.size(), t.columns.size());
        std::vector<double> row;
        row.reserve(f.size());
        for (std::size_t c = 0; c < f.size(); ++c) {
            const std::string field = fmt::format("column '{}'", printable(t.columns[c]));
            const double v = parseDouble(f[c], fmt::format("{} of {}", field, where));
            if (!(mayBeNaN(t.columns[c]) && std::isnan(v))) requireFiniteValue(v, where, field);
            row.push_back(v);
        }
        t.rows.push_back(std::move(row));
    }
    if (t.columns.empty()) fail("{}: no header line", path);
    return t;
}

Table readEneFile(const std::string& path) {
    Table t = readTable(path);
    // MercuryDPM's older header names
    const std::pair<const char*, const char*> old[] = {{"t", "time"}, {"ene_gra", "gravitEnergy"},  {"ene_kin", "traKineticEnergy"},
                                                       {"ene_rot", "rotKineticEnergy"}, {"ene_ela", "elasticEnergy"},
                                                       {"X_COM", "centerOfMassX"},   {"Y_COM", "centerOfMassY"},
                                                       {"Z_COM", "centerOfMassZ"}};
    for (auto& c : t.columns)
        for (auto& [o, n] : old)
            if (c == o) {
                c = n;
                t.oldHeader = true;
            }
    return t;
}

namespace {
/// A `BP x y z vx vy vz r ax ay az wx wy wz invMass invInertia indSpecies ...` particle of MercuryDPM's
/// restart_version 2 and 3 (after an optional `TSP`, then its tangential springs).
RestartParticle oldLayoutParticle(const std::vector<std::string>& t, std::size_t from, const std::string& where) {
    constexpr std::array<const char*, 16> names{"x",  "y",  "z",  "vx",      "vy",         "vz",        "r", "ax",
                                                "ay", "az", "wx", "wy", "wz", "invMass", "invInertia", "indSpecies"};
    if (t.size() < from + names.size())
        fail("{}: expected at least {} values after '{}' (x y z vx vy vz r ax ay az wx wy wz invMass invInertia "
             "indSpecies), found {}",
             where, names.size(), t[from - 1], t.size() - from);
    std::vector<std::string> head(t.begin() + static_cast<long>(from), t.begin() + static_cast<long>(from + 16));
    const auto v = finiteNumbers(head, where, names);
    if (!(v[6] > 0)) fail("{}: r {} m must be > 0", where, v[6]);
    if (!(v[13] >= 0)) fail("{}: invMass {} 1/kg must be >= 0", where, v[13]);
    RestartParticle p;
    static_cast<DataParticle&>(p) = {{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[10], v[11], v[12]}, v[6], 0};
    p.info = static_cast<double>(parseIntInRange(t[from + 15], where, "indSpecies", 0, INT_MAX));
    p.invMass = v[13];
    return p;
}

/// 1/mass of a key-value particle line: MercuryDPM's invMass, or our mass (infinite when fixed); NaN without either.
double restartInverseMass(const KeyValueLine& l, const std::string& where) {
    if (l.has("invMass")) {
        const double inv = l.getDouble("invMass");
        if (!(inv >= 0)) fail("{}: invMass {} 1/kg must be >= 0", where, inv);
        return inv;
    }
    if (!l.has("mass")) return std::numeric_limits<double>::quiet_NaN();
    const double m = l.getDouble("mass");
    if (!(m > 0)) fail("{}: mass {} kg must be > 0", where, m);
    return l.has("fixed") && l.getIntInRange("fixed", 0, 1) == 1 ? 0.0 : 1.0 / m;
}

/// A key-value wall line: type, species, position, velocity and its normal, ours or from MercuryDPM's orientation.
RestartWall restartWall(const KeyValueLine& l, const std::string& where) {
    RestartWall w;
    w.type = l.tokens()[0];
    if (l.has("indSpecies")) w.species = static_cast<unsigned>(l.getIntInRange("indSpecies", 0, INT_MAX));
    if (l.has("position")) w.position = l.getVec3D("position");
    if (l.has("velocity")) w.velocity = l.getVec3D("velocity");
    if (l.has("normal")) {
        w.normal = l.getVec3D("normal");
        w.hasNormal = true;
    } else if (l.has("orientation")) {
        double qq[4];
        for (int k = 0; k < 4; ++k) qq[k] = parseFinite(l.after("orientation", k), where, "orientation");
        const double len = std::sqrt(qq[0] * qq[0] + qq[1] * qq[1] + qq[2] * qq[2] + qq[3] * qq[3]);
        // MercuryDPM writes unit quaternions to 15 digits
        if (!(std::abs(len - 1) <= 1e-9))
            fail("{}: orientation {} {} {} {} has length {}; it must be a unit quaternion", where, qq[0], qq[1], qq[2],
                 qq[3], len);
        w.normal = normalFromWallOrientation(qq);
        w.hasNormal = true;
    }
    return w;
}

/// A key-value interaction line: the pair (or particle and wall) and the sliding spring.
RestartContact restartContact(const KeyValueLine& l, const std::string& where) {
    RestartContact c;
    c.type = l.tokens()[0];
    c.wall = !l.has("particleIds");
    const char* key = c.wall ? "particleWallIds" : "particleIds";
    c.p = static_cast<unsigned>(parseIntInRange(l.after(key, 0), where, key, 0, INT_MAX));
    c.i = static_cast<unsigned>(parseIntInRange(l.after(key, 1), where, key, 0, INT_MAX));
    if (l.has("slidingSpring")) c.slidingSpring = l.getVec3D("slidingSpring");
    return c;
}
} // namespace

RestartSummary readRestartSummary(const std::string& path) {
    auto in = open(path, ".restart");
    LineReader lines(in, path);
    RestartSummary s;
    std::string line;
    bool first = true, oldLayout = false;
    std::string section, sectionLine; // the section being read, and its header's line
    long long remaining = 0;          // its lines still to come
    while (lines.next(line)) {
        auto t = tokenize(line);
        if (t.empty()) continue;
        const std::string where = lines.where();
        KeyValueLine l(t, where);
        l.requireFinite();
        if (first) {
            first = false;
            if (t[0] == "dpm-impact-restart") s.format = "dpm-impact";
            else if (t[0] == "MercuryDPM") s.format = "MercuryDPM";
            else if (t[0] == "restart_version") {
                s.format = "MercuryDPM";
                oldLayout = true;
                const auto v = t.size() == 2 ? parseIntInRange(t[1], where, "restart_version", 2, 3) : 0;
                if (v == 0) fail("{}: expected 'restart_version 2' or 'restart_version 3'", where);
                s.version = fmt::format("restart_version {}", v);
                continue;
            } else
                fail("{}: not a restart file (first word '{}'; expected dpm-impact-restart, MercuryDPM or "
                     "restart_version)",
                     where, printable(t[0]));
            if (t.size() > 1) s.version = t[1];
            if (l.has("name")) s.name = l.after("name");
            continue;
        }
        static const char* const sections[] = {"Species", "Walls", "Boundaries", "Particles", "Interactions"};
        if (t.size() == 2 && std::find(std::begin(sections), std::end(sections), t[0]) != std::end(sections)) {
            if (remaining > 0)
                fail("{}: '{}' where {} more {} lines were due (from {})", where, t[0], remaining, section, sectionLine);
            section = t[0];
            sectionLine = where;
            remaining = parseIntInRange(t[1], where, section, 0, maxParticles);
            if (section == "Species") remaining = 0; // N species, then their mixed pairs too: not counted
            continue;
        }
        // a line of a section; a particle line outside one is read as well (a hand-written file)
        const bool looseParticle = !oldLayout && t[0].size() > 8 && t[0].ends_with("Particle");
        if (remaining > 0 || looseParticle) {
            const std::string kind = remaining > 0 ? section : std::string("Particles");
            if (remaining > 0) --remaining;
            if (kind == "Walls") {
                s.wallTypes.push_back(t[0]);
                if (!oldLayout) s.walls.push_back(restartWall(l, where));
            } else if (kind == "Boundaries") {
                ++s.boundaryTypes[t[0]];
            } else if (kind == "Interactions") {
                ++s.interactions;
                ++s.interactionTypes[t[0]];
                if (!oldLayout && (l.has("particleIds") || l.has("particleWallIds")))
                    s.contacts.push_back(restartContact(l, where));
            } else if (kind == "Particles") {
                if (oldLayout) {
                    const std::size_t bp = t[0] == "TSP" && t.size() > 1 ? 1 : 0;
                    if (t[bp] != "BP") {
                        ++s.unreadParticleTypes[t[0]];
                        continue;
                    }
                    s.particles.push_back(oldLayoutParticle(t, bp + 1, where));
                    ++s.particleTypes[bp ? "TSP BP" : "BP"];
                    continue;
                }
                // any particle type: its common fields
                if (!l.has("position") || !l.has("radius")) {
                    ++s.unreadParticleTypes[t[0]];
                    continue;
                }
                RestartParticle p;
                p.position = l.getVec3D("position");
                if (l.has("velocity")) p.velocity = l.getVec3D("velocity");
                if (l.has("angularVelocity")) p.angularVelocity = l.getVec3D("angularVelocity");
                p.radius = l.getDouble("radius");
                if (!(p.radius > 0)) fail("{}: radius {} m must be > 0", where, p.radius);
                if (l.has("indSpecies")) p.info = static_cast<double>(l.getIntInRange("indSpecies", 0, INT_MAX));
                p.invMass = restartInverseMass(l, where);
                s.particles.push_back(p);
                ++s.particleTypes[t[0]];
            }
            continue;
        }
        if (oldLayout) {
            if (t[0] == "name" && t.size() > 1) s.name = t[1];
            if (t[0] == "dt" && l.has("t")) {
                s.timeStep = l.getDouble("dt");
                s.time = l.getDouble("t");
                if (!(s.timeStep > 0) || !(s.time >= 0))
                    fail("{}: dt {} s must be > 0 and t {} s >= 0", where, s.timeStep, s.time);
            }
        } else if (l.has("timeStep") && l.has("time")) {
            s.timeStep = l.getDouble("timeStep");
            s.time = l.getDouble("time");
            if (!(s.timeStep > 0) || !(s.time >= 0))
                fail("{}: timeStep {} s must be > 0 and time {} s >= 0", where, s.timeStep, s.time);
        }
    }
    if (first) fail("{}: empty restart file", path);
    if (remaining > 0) fail("{}: the file ends {} {} lines short (from {})", path, remaining, section, sectionLine);
    return s;
}

double JsonObject::number(const std::string& key) const {
    return parseFinite(text(key), source, fmt::format("key '{}'", printable(key)));
}

const std::string& JsonObject::text(const std::string& key) const {
    auto it = values.find(key);
    if (it == values.end()) fail("{}: no key '{}'", source, printable(key));
    return it->second;
}

JsonObject readJson(const std::string& path) {
    const std::string s = readFileText(path, "JSON file", maxJsonBytes);
    JsonObject j;
    j.source = path;
    std::size_t i = s.find('{');
    if (i == std::string::npos) fail("{}: not a JSON object", path);
    auto skip = [&] {
        while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    };
    auto str = [&] {
        std::string out;
        ++i; // opening quote
        while (i < s.size() && s[i] != '"') {
            if (s[i] == '\\' && i + 1 < s.size()) ++i;
            out += s[i++];
        }
        ++i;
        return out;
    };
    ++i;
    for (;;) {
        skip();
        if (i >= s.size()) fail("{}: unterminated object", path);
        if (s[i] == '}') break;
        if (s[i] == ',') {
            ++i;
            continue;
        }
        if (s[i] != '"') fail("{}: expected a key at offset {}", path, i);
        const std::string key = str();
        skip();
        if (i >= s.size() || s[i] != ':') fail("{}: expected ':' after '{}'", path, printable(key));
        ++i;
        skip();
        if (i < s.size() && s[i] == '"') {
            j.values[key] = str();
        } else {
            const std::size_t b = i;
            while (i < s.size() && s[i] != ',' && s[i] != '}' && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
            j.values[key] = s.substr(b, i - b);
        }
    }
    return j;
}

} // namespace dpm::analysis
