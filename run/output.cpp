#include "run/output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string_view>
#include <set>

#include "common/error.hpp"
#include "common/files.hpp"
#include "common/json.hpp"
#include "flow/energy.hpp"

namespace flapsim::run {

std::vector<VtkField> flow_fields(const flow::Block& b) {
  const auto& L = b.L;
  const std::size_t np = std::size_t(L.points());
  VtkField p{"p", 1, {}}, vel{"velocity", 3, {}}, vort{"vorticity", 3, {}}, Q{"Q", 1, {}};
  p.data.reserve(np); vel.data.reserve(3 * np); vort.data.reserve(3 * np); Q.data.reserve(np);
  for (int k = 0; k < L.nk; ++k)
    for (int j = 0; j < L.nj; ++j)
      for (int i = 0; i < L.ni; ++i) {
        long o = L.at(i, j, k);
        p.data.push_back(b.q[0][o]);
        for (int c = 0; c < 3; ++c) vel.data.push_back(b.q[1 + c][o]);
        double g[3][3];   // g[c][x] = ∂u_c/∂x_x
        flow::velocity_gradient(b, i, j, k, g);
        vort.data.push_back(g[2][1] - g[1][2]);
        vort.data.push_back(g[0][2] - g[2][0]);
        vort.data.push_back(g[1][0] - g[0][1]);
        double ss = 0, oo = 0;
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c) {
            double sym = 0.5 * (g[a][c] + g[c][a]), asym = 0.5 * (g[a][c] - g[c][a]);
            ss += sym * sym; oo += asym * asym;
          }
        Q.data.push_back(0.5 * (oo - ss));
      }
  return {p, vel, vort, Q};
}

// probes/<name>.csv: x, y, z, p, u, v, w (points no block holds are skipped).
static void write_line_probe(const std::filesystem::path& path, const std::vector<ProbeSample>& s) {
  CsvWriter w(path, {{"x", "c"}, {"y", "c"}, {"z", "c"}, {"p", "rho U^2"}, {"u", "U"}, {"v", "U"}, {"w", "U"}});
  for (const auto& p : s)
    if (p.found) w.row({p.x[0], p.x[1], p.x[2], p.q[0], p.q[1], p.q[2], p.q[3]});
}

std::vector<LineProbe> read_probes(const Section& root) {
  std::vector<LineProbe> out;
  std::set<std::string> names;   // a probe's name is its CSV file: one each
  for (Section p : root.array("probe")) {
    LineProbe lp;
    lp.name = p.require_string("name");
    if (lp.name.empty() || lp.name.find('/') != std::string::npos) p.fail("name", "a non-empty file name without '/'", lp.name);
    if (!names.insert(lp.name).second) p.fail("name", "a probe name no other [[probe]] has", "a second \"" + lp.name + "\"");
    p.choice("type", "line", {"line"});
    lp.from = p.get("from", lp.from);
    lp.to = p.get("to", lp.to);
    lp.points = int(p.in_range("points", 101, 2, kMaxProbePoints, "points on a line probe"));
    out.push_back(lp);
  }
  return out;
}

Json write_probes(const std::filesystem::path& out, const std::vector<LineProbe>& probes, const LineSampler& sample, Json& results) {
  Json files = Json(Json::Array{});
  for (const auto& p : probes) {
    const auto line = sample(p);
    write_line_probe(out / "probes" / (p.name + ".csv"), line);
    files.push_back("probes/" + p.name + ".csv");
    Json& e = results["probes"][p.name];
    const char* var[4] = {"p", "u", "v", "w"};
    for (int c = 0; c < 4; ++c) {
      double lo = 1e300, hi = -1e300;
      for (const auto& q : line)
        if (q.found) { lo = std::min(lo, q.q[c]); hi = std::max(hi, q.q[c]); }
      if (hi < lo) continue;
      e[std::string(var[c]) + "_min"] = lo;
      e[std::string(var[c]) + "_max"] = hi;
    }
  }
  return files;
}

namespace fs = std::filesystem;

namespace {

const char kMagic1[8] = {'F', 'L', 'A', 'P', 'C', 'K', 'P', '1'};   // single block, q and qn
const char kMagic2[8] = {'F', 'L', 'A', 'P', 'C', 'K', 'P', '2'};   // any blocks, run state
const char kEnd2[8] = {'F', 'L', 'A', 'P', 'E', 'N', 'D', '2'};
const char kMagic3[8] = {'F', 'L', 'A', 'P', 'C', 'K', 'P', '3'};   // and problem, counts, checksum
const char kEnd3[8] = {'F', 'L', 'A', 'P', 'E', 'N', 'D', '3'};

// Every byte goes through the checksum.
struct Writer {
  AtomicFile& f;
  std::uint64_t h = kFnvBasis;
  void bytes(const void* p, std::size_t n) { f.write(p, n); h = fnv1a64(p, n, h); }
  void i64(long v) { const std::int64_t x = v; bytes(&x, sizeof x); }
  void f64(double v) { bytes(&v, sizeof v); }
  void str(const std::string& s) { i64(long(s.size())); bytes(s.data(), s.size()); }
  void f64s(const std::vector<double>& v) { i64(long(v.size())); bytes(v.data(), v.size() * sizeof(double)); }
};

// Reads the checkpoint's bytes; anything short of what the header promises is a foreign or
// truncated file.
struct Reader {
  std::string_view data;
  std::string file;
  std::size_t at = 0;
  [[noreturn]] void bad(const std::string& what) const {
    throw InputError(file, "", "a checkpoint written by flapsim", what);
  }
  const char* take(std::size_t n) {
    if (data.size() - at < n) bad("a truncated file (" + std::to_string(data.size()) + " bytes)");
    const char* p = data.data() + at;
    at += n;
    return p;
  }
  template <class T> T pod() { T v; std::memcpy(&v, take(sizeof v), sizeof v); return v; }
  long i64() { return long(pod<std::int64_t>()); }
  double f64() { return pod<double>(); }
  long count(std::size_t item_bytes) {
    long n = i64();
    if (n < 0 || std::size_t(n) > (data.size() - at) / std::max<std::size_t>(1, item_bytes)) bad("a corrupt count " + std::to_string(n));
    return n;
  }
  std::string str() { long n = count(1); return std::string(take(std::size_t(n)), std::size_t(n)); }
  std::vector<double> f64s() {
    std::vector<double> v(std::size_t(count(8)));
    for (double& x : v) x = f64();
    return v;
  }
};

std::string dims_text(const std::array<int, 3>& d) {
  return std::to_string(d[0]) + "x" + std::to_string(d[1]) + "x" + std::to_string(d[2]);
}

void write_levels(Writer& w, const flow::Block& b) {
  const auto& L = b.L;
  for (const kernels::FieldSet* fs : {&b.q, &b.qn})
    for (int c = 0; c < 4; ++c)
      for (int k = 0; k < L.nk; ++k)
        for (int j = 0; j < L.nj; ++j) w.bytes((*fs)[c] + L.at(0, j, k), sizeof(double) * std::size_t(L.ni));
}

std::vector<double> read_levels(Reader& r, const std::array<int, 3>& d) {
  std::vector<double> v(2 * 4 * std::size_t(d[0]) * std::size_t(d[1]) * std::size_t(d[2]));
  std::memcpy(v.data(), r.take(v.size() * sizeof(double)), v.size() * sizeof(double));
  return v;
}

// The shortest of %.15g and %.17g that reads back as the same double (Re 100 shows as 100).
std::string exact_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.15g", v);
  if (std::strtod(b, nullptr) != v) std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string values_text(const std::vector<double>& v) {
  std::string s = v.size() == 1 ? "" : "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + exact_text(v[i]);
  return s + (v.size() == 1 ? "" : "]");
}

// Bitwise: -0.0 differs from 0.0 and a NaN equals itself; either changes the discrete problem's
// bits or is the same input read twice.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// What no run writes: a count out of range, a non-finite or negative time, a reference residual
// that is not positive after iterations, a non-finite value of the state or the sums.
void check_values(const Reader& r, const Checkpoint& ck) {
  const CheckpointMeta& m = ck.meta;
  auto range = [&](const char* what, long v, long lo, long hi) {
    if (v < lo || v > hi) r.bad(std::string(what) + " " + std::to_string(v) + " (a damaged file: it lies outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "])");
  };
  range("a step", m.step, 0, kMaxCheckpointSteps);
  range("an iteration count", m.iterations, 0, std::numeric_limits<int>::max());
  if (m.format >= 3) {
    range("a count of steps not converged", m.steps_not_converged, 0, m.step);
    range("a pseudo-iteration count", m.pseudo_iterations, 0, std::numeric_limits<long>::max());
  }
  auto finite = [&](const char* what, double v, bool positive = false) {
    if (!std::isfinite(v) || v < 0 || (positive && v == 0)) r.bad(std::string(what) + " " + exact_text(v));
  };
  finite("a time", m.time);
  finite("a previous time step", m.dt_prev);
  finite("a reference residual", m.res0, m.iterations > 0);   // set at the first iteration, from a residual > 0
  for (const auto& g : m.sums)
    for (double v : g)
      if (!std::isfinite(v)) r.bad("a running sum " + exact_text(v));
  const char* var[4] = {"p", "u", "v", "w"};
  for (const Checkpoint::BlockState& s : ck.blocks) {
    const std::size_t n = std::size_t(s.dims[0]) * std::size_t(s.dims[1]) * std::size_t(s.dims[2]);
    for (std::size_t o = 0; o < s.values.size(); ++o)
      if (!std::isfinite(s.values[o])) {
        const std::size_t node = o % n;
        const std::size_t i = node % std::size_t(s.dims[0]), j = node / std::size_t(s.dims[0]) % std::size_t(s.dims[1]),
                          k = node / (std::size_t(s.dims[0]) * std::size_t(s.dims[1]));
        r.bad("a state that is not finite: " + std::string(var[o / n % 4]) + " = " + exact_text(s.values[o]) + " at node (" +
              std::to_string(i) + ", " + std::to_string(j) + ", " + std::to_string(k) + ") of block '" + s.name + "', level " +
              (o < 4 * n ? "n" : "n-1"));
      }
  }
}

}  // namespace

double grid_signature(const flow::Block& b) {
  const auto& L = b.L;
  std::uint64_t h = kFnvBasis;
  for (int c = 0; c < 3; ++c)
    for (int k = 0; k < L.nk; ++k)
      for (int j = 0; j < L.nj; ++j) h = fnv1a64(b.xb[c] + L.at(0, j, k), sizeof(double) * std::size_t(L.ni), h);
  return double(h >> 11);
}

double motion_signature(const std::function<RigidMotion(double)>& law, double period, int samples) {
  std::uint64_t h = kFnvBasis;
  for (int k = 0; k < samples; ++k) {
    const RigidMotion m = law(period * double(k) / double(samples));
    for (const Array3* v : {&m.X0, &m.V0, &m.A0, &m.R[0], &m.R[1], &m.R[2], &m.omega, &m.omega_dot}) h = fnv1a64(v->data(), sizeof(*v), h);
  }
  return double(h >> 11);
}

void check_problem(const fs::path& file, const ProblemParams& checkpoint, const ProblemParams& run) {
  std::string key, diffs, expected;
  auto differs = [&](const std::string& name, const std::string& ck, const std::string& now) {
    if (key.empty()) { key = name; expected = "the value the checkpoint was written with (" + ck + ")"; }
    diffs += (diffs.empty() ? "" : "; ") + name + " = " + now + " (checkpoint: " + ck + ")";
  };
  for (const ProblemParam& p : run) {
    auto it = std::find_if(checkpoint.begin(), checkpoint.end(), [&](const ProblemParam& c) { return c.name == p.name; });
    if (it == checkpoint.end()) differs(p.name, "none: a checkpoint of another kind of run", values_text(p.value));
    else if (!same_bits(it->value, p.value)) differs(p.name, values_text(it->value), values_text(p.value));
  }
  for (const ProblemParam& c : checkpoint)
    if (std::none_of(run.begin(), run.end(), [&](const ProblemParam& p) { return p.name == c.name; }))
      differs(c.name, values_text(c.value), "none: this run is of another kind");
  if (!key.empty())
    throw InputError(file.string(), key, expected + ": a restart continues the same discrete problem", diffs);
}

fs::path checkpoint_dir_of(const std::string& restart) {
  fs::path p(restart);
  if (fs::exists(p / "checkpoint")) return p / "checkpoint";
  return p;
}

fs::path checkpoint_file(const fs::path& dir, const std::string& name) { return dir / (name + ".bin"); }

// No connectivity state: donor cells are chosen by a total order (graph/overset.cpp better()),
// so the connectivity rebuilt from the restored positions is the continuous run's.
void write_checkpoint(const fs::path& dir, const std::string& name, std::span<const flow::Block> blocks, const CheckpointMeta& m) {
  AtomicFile f(checkpoint_file(dir, name));
  Writer w{f};
  w.bytes(kMagic3, 8);
  w.str(m.case_name);
  w.i64(long(m.problem.size()));
  for (const ProblemParam& p : m.problem) { w.str(p.name); w.f64s(p.value); }
  w.i64(m.step);
  w.f64(m.time);
  w.f64(m.dt_prev);
  w.i64(m.iterations);
  w.f64(m.res0);
  w.i64(m.pseudo_iterations);
  w.i64(m.steps_not_converged);
  w.i64(long(m.sums.size()));
  for (const auto& g : m.sums) w.f64s(g);
  w.i64(long(m.fields.size()));
  for (const auto& [t, file] : m.fields) { w.f64(t); w.str(file); }
  w.i64(long(blocks.size()));
  for (const flow::Block& b : blocks) {
    w.str(b.name);
    for (int n : {b.L.ni, b.L.nj, b.L.nk}) w.i64(n);
    write_levels(w, b);
  }
  w.bytes(kEnd3, 8);
  f.write_pod(w.h);
  f.commit();
  Json meta = Json::object();
  meta["case"] = m.case_name;
  meta["file"] = name + ".bin";
  meta["format"] = 3;
  meta["step"] = m.step;
  meta["time"] = m.time;
  meta["dt_prev"] = m.dt_prev;
  meta["iterations"] = m.iterations;
  Json pr = Json::object();
  for (const ProblemParam& p : m.problem) pr[p.name] = p.value.size() == 1 ? Json(p.value[0]) : Json::array(p.value);
  meta["problem"] = pr;
  Json bl = Json::object();
  for (const flow::Block& b : blocks) bl[b.name] = Json::array(std::vector<int>{b.L.ni, b.L.nj, b.L.nk});
  meta["blocks"] = bl;
  atomic_write(dir / "checkpoint.json", meta.dump());
}

Checkpoint read_checkpoint(const fs::path& dir, const std::string& name, const std::string& case_name,
                           std::span<const flow::Block> blocks) {
  const auto path = checkpoint_file(dir, name);
  std::string data;
  try {
    data = read_file(path);
  } catch (const std::exception&) {
    std::string others;   // checkpoints of other cases in the folder
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().extension() == ".bin") others += (others.empty() ? "" : ", ") + e.path().filename().string();
    throw InputError(path.string(), "", "a checkpoint written by flapsim (--restart DIR names a run's checkpoint folder or its out folder)",
                     others.empty() ? "no such file" : "no such file; the folder holds " + others + " (another case's)");
  }
  Reader r{data, path.string()};
  const char* magic = r.take(8);
  Checkpoint ck;
  auto expect_blocks = [&](std::size_t n) {
    if (n != blocks.size())
      throw InputError(path.string(), "", "a checkpoint of " + std::to_string(blocks.size()) + " block(s)", std::to_string(n) + " block(s)");
  };
  auto expect_block = [&](std::size_t bi, const Checkpoint::BlockState& s) {
    const flow::Block& b = blocks[bi];
    const std::array<int, 3> d{b.L.ni, b.L.nj, b.L.nk};
    if (s.name != b.name)
      throw InputError(path.string(), "", "block " + std::to_string(bi + 1) + " named '" + b.name + "'", "'" + s.name + "'");
    if (s.dims != d)
      throw InputError(path.string(), "", "block '" + b.name + "' of " + dims_text(d) + " nodes", dims_text(s.dims));
  };
  CheckpointMeta& m = ck.meta;
  if (std::memcmp(magic, kMagic1, 8) == 0) {   // the single-block format before multi-block runs
    m.format = 1;
    expect_blocks(1);
    Checkpoint::BlockState s;
    s.name = blocks[0].name;
    for (int& n : s.dims) n = r.pod<std::int32_t>();
    expect_block(0, s);
    m.case_name = case_name;
    m.step = r.i64();
    m.time = r.f64();
    m.dt_prev = r.f64();
    m.iterations = r.i64();
    m.res0 = r.f64();
    s.values = read_levels(r, s.dims);
    ck.blocks.push_back(std::move(s));
  } else if (std::memcmp(magic, kMagic2, 8) == 0 || std::memcmp(magic, kMagic3, 8) == 0) {
    m.format = magic[7] - '0';
    if (m.format == 3) {   // the checksum first: nothing of a damaged file is read
      std::uint64_t stored = 0;
      if (data.size() < 16) r.bad("a truncated file (" + std::to_string(data.size()) + " bytes)");
      std::memcpy(&stored, data.data() + data.size() - 8, 8);
      if (fnv1a64(data.data(), data.size() - 8) != stored)
        r.bad("a file whose checksum does not match its contents (damaged or truncated: " + std::to_string(data.size()) + " bytes)");
      r.data = std::string_view(data).substr(0, data.size() - 8);
    }
    m.case_name = r.str();
    if (m.case_name != case_name)
      throw InputError(path.string(), "", "a checkpoint of case '" + case_name + "'", "one of case '" + m.case_name + "'");
    if (m.format == 3) {
      m.problem.resize(std::size_t(r.count(16)));
      for (ProblemParam& p : m.problem) { p.name = r.str(); p.value = r.f64s(); }
    }
    m.step = r.i64();
    m.time = r.f64();
    m.dt_prev = r.f64();
    m.iterations = r.i64();
    m.res0 = r.f64();
    if (m.format == 3) {
      m.pseudo_iterations = r.i64();
      m.steps_not_converged = r.i64();
      m.sums.resize(std::size_t(r.count(8)));
      for (auto& g : m.sums) g = r.f64s();
    } else {
      m.sums.push_back(r.f64s());
    }
    m.fields.resize(std::size_t(r.count(16)));
    for (auto& [t, file] : m.fields) { t = r.f64(); file = r.str(); }
    const long nb = r.count(1);
    expect_blocks(std::size_t(nb));
    for (std::size_t bi = 0; bi < std::size_t(nb); ++bi) {
      Checkpoint::BlockState s;
      s.name = r.str();
      for (int& n : s.dims) n = int(r.i64());
      expect_block(bi, s);
      s.values = read_levels(r, s.dims);
      ck.blocks.push_back(std::move(s));
    }
    if (std::memcmp(r.take(8), m.format == 3 ? kEnd3 : kEnd2, 8) != 0) r.bad("no end marker");
  } else {
    r.bad("a file of another format");
  }
  if (r.at != r.data.size()) r.bad("a file " + std::to_string(r.data.size() - r.at) + " bytes longer than its contents");
  check_values(r, ck);
  return ck;
}

void restore_fields(const Checkpoint& ck, std::span<flow::Block> blocks) {
  for (std::size_t bi = 0; bi < blocks.size(); ++bi) {
    flow::Block& b = blocks[bi];
    const auto& L = b.L;
    const double* p = ck.blocks[bi].values.data();
    for (kernels::FieldSet* fs : {&b.q, &b.qn}) {
      for (int c = 0; c < 4; ++c)
        for (int k = 0; k < L.nk; ++k)
          for (int j = 0; j < L.nj; ++j) {
            std::memcpy((*fs)[c] + L.at(0, j, k), p, sizeof(double) * std::size_t(L.ni));
            p += L.ni;
          }
      flow::fill_ghosts(b, *fs);
    }
  }
}

void trim_history(const fs::path& path, double last) {
  char printed[32];   // `last` as the history rows print it (CsvWriter: %.10g), so its own row stays
  std::snprintf(printed, sizeof printed, "%.10g", last);
  const double upto = std::strtod(printed, nullptr);
  if (!fs::exists(path)) return;
  const std::string text = read_file(path);
  std::string kept;
  std::size_t at = 0;
  bool header = true;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string::npos) break;   // a row cut short by a kill
    const std::string line = text.substr(at, end + 1 - at);
    if (header || std::strtod(line.c_str(), nullptr) <= upto) kept += line;
    header = false;
    at = end + 1;
  }
  atomic_write(path, kept);
}

}  // namespace flapsim::run
