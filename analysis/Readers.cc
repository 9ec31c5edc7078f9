// SPDX-License-Identifier: MIT
#include "Readers.h"

#include "core/Error.h"
#include "core/io/TextIO.h"

#include <algorithm>
#include <cctype>
#include <iterator>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace dpm::analysis {

namespace {
std::ifstream open(const std::string& path, const char* what) {
    return openInputFile(path, fmt::format("{} file", what));
}
std::vector<double> numbers(const std::vector<std::string>& t, const std::string& where, std::size_t from = 0) {
    std::vector<double> v;
    for (std::size_t i = from; i < t.size(); ++i) v.push_back(parseDouble(t[i], where));
    return v;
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

std::vector<DataFrame> readDataFile(const std::string& path) {
    auto in = open(path, ".data");
    std::vector<DataFrame> frames;
    std::string line;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        auto t = tokenize(line);
        if (t.empty()) continue;
        const std::string where = fmt::format("{} line {}", path, lineNo);
        if (t.size() != 8) fail("{}: expected a frame header 'N time xmin ymin zmin xmax ymax zmax' (3-D), found {} values",
                                where, t.size());
        auto h = numbers(t, where);
        DataFrame f;
        const auto n = static_cast<std::size_t>(h[0]);
        f.time = h[1];
        f.min = {h[2], h[3], h[4]};
        f.max = {h[5], h[6], h[7]};
        for (std::size_t k = 0; k < n; ++k) {
            if (!std::getline(in, line)) fail("{}: truncated frame at time {} ({} of {} particles)", path, f.time, k, n);
            ++lineNo;
            auto p = tokenize(line);
            if (p.size() != 14) fail("{} line {}: expected 14 columns, found {}", path, lineNo, p.size());
            auto v = numbers(p, fmt::format("{} line {}", path, lineNo));
            f.particles.push_back({{v[0], v[1], v[2]}, {v[3], v[4], v[5]}, {v[10], v[11], v[12]}, v[6], v[13]});
        }
        frames.push_back(std::move(f));
    }
    return frames;
}

std::vector<FstatFrame> readFstatFile(const std::string& path) {
    auto in = open(path, ".fstat");
    std::vector<FstatFrame> frames;
    std::string line;
    std::size_t lineNo = 0;
    int headerLine = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        auto t = tokenize(line);
        if (t.empty()) continue;
        const std::string where = fmt::format("{} line {}", path, lineNo);
        if (t[0] == "#") {
            auto v = numbers(t, where, 1);
            if (headerLine == 0 || headerLine == 3) {
                frames.emplace_back();
                if (v.empty()) fail("{}: frame header without time", where);
                frames.back().time = v[0];
                headerLine = 1;
            } else if (headerLine == 1) {
                if (v.size() >= 6) {
                    frames.back().min = {v[0], v[1], v[2]};
                    frames.back().max = {v[3], v[4], v[5]};
                }
                headerLine = 2;
            } else {
                if (v.size() >= 2) {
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
        auto v = numbers(t, where);
        FstatContact c;
        c.time = v[0];
        c.i = static_cast<int>(v[1]);
        c.j = static_cast<int>(v[2]);
        c.contactPoint = {v[3], v[4], v[5]};
        c.overlap = v[6];
        c.tangentialOverlap = std::abs(v[7]); // MercuryDPM writes it with either sign
        c.normalForce = v[8];
        c.tangentialForce = v[9];
        c.normal = {v[10], v[11], v[12]};
        c.tangent = {v[13], v[14], v[15]};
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
    Table t;
    t.source = path;
    std::string line;
    std::size_t lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        const auto f = syntax == TableSyntax::Blanks ? tokenize(line) : fields(trimmed(line, false));
        if (f.empty() || f[0].empty() || f[0][0] == '#') continue;
        if (t.columns.empty()) {
            t.columns = f;
            continue;
        }
        if (f.size() != t.columns.size())
            fail("{} line {}: {} values for {} columns", path, lineNo, f.size(), t.columns.size());
        std::vector<double> row;
        row.reserve(f.size());
        for (std::size_t c = 0; c < f.size(); ++c)
            row.push_back(parseDouble(f[c], fmt::format("column '{}' of {} line {}", t.columns[c], path, lineNo)));
        t.rows.push_back(std::move(row));
    }
    if (t.columns.empty()) fail("{}: no header line", path);
    return t;
}

Table readEneFile(const std::string& path) {
    Table t = readTable(path);
    // MercuryDPM's older header names
    const std::pair<const char*, const char*> old[] = {{"ene_gra", "gravitEnergy"},  {"ene_kin", "traKineticEnergy"},
                                                       {"ene_rot", "rotKineticEnergy"}, {"ene_ela", "elasticEnergy"},
                                                       {"X_COM", "centerOfMassX"},   {"Y_COM", "centerOfMassY"},
                                                       {"Z_COM", "centerOfMassZ"}};
    for (auto& c : t.columns)
        for (auto& [o, n] : old)
            if (c == o) c = n;
    return t;
}

RestartSummary readRestartSummary(const std::string& path) {
    auto in = open(path, ".restart");
    RestartSummary s;
    std::string line;
    bool first = true;
    while (std::getline(in, line)) {
        auto t = tokenize(line);
        if (t.empty()) continue;
        KeyValueLine l(t, path);
        if (first) {
            first = false;
            if (t[0] == "dpm-impact-restart") s.format = "dpm-impact";
            else if (t[0] == "MercuryDPM") s.format = "MercuryDPM";
            else fail("{}: not a restart file (first word '{}')", path, t[0]);
            if (l.has("name")) s.name = l.after("name");
            continue;
        }
        if (l.has("timeStep") && l.has("time")) {
            s.timeStep = l.getDouble("timeStep");
            s.time = l.getDouble("time");
        } else if (t[0] == "BaseParticle" || t[0] == "SphericalParticle") {
            DataParticle p;
            p.position = l.getVec3D("position");
            p.velocity = l.getVec3D("velocity");
            if (l.has("angularVelocity")) p.angularVelocity = l.getVec3D("angularVelocity");
            p.radius = l.getDouble("radius");
            p.info = static_cast<double>(l.getInt("indSpecies"));
            s.particles.push_back(p);
        } else if (t[0].find("Wall") != std::string::npos && l.has("id") && l.has("indSpecies")) {
            s.wallTypes.push_back(t[0]);
        } else if (t[0].find("Interaction") != std::string::npos && t[0] != "Interactions" &&
                   (l.has("particleIds") || l.has("particleWallIds"))) {
            ++s.interactions;
        }
    }
    return s;
}

double JsonObject::number(const std::string& key) const { return parseDouble(text(key), key); }

const std::string& JsonObject::text(const std::string& key) const {
    auto it = values.find(key);
    if (it == values.end()) fail("{}: no key '{}'", source, key);
    return it->second;
}

JsonObject readJson(const std::string& path) {
    auto in = open(path, "JSON");
    std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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
        if (i >= s.size() || s[i] != ':') fail("{}: expected ':' after '{}'", path, key);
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
