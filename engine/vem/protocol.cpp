#include "protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "binary_io.hpp"
#include "dem/errors.hpp"
#include "dem/observables.hpp"
#include "dem/rng.hpp"
#include "dem/system.hpp"
#include "json_reader.hpp"
#include "machine_info.hpp"
#include "placement.hpp"
#include "relaxation.hpp"
#include "scene_json.hpp"
#include "snapshot_io.hpp"

namespace vem::protocol {

namespace fs = std::filesystem;
using vem::dem::Vec3;

namespace {


constexpr std::uint8_t kStructural = 0;
constexpr std::uint8_t kVoid = 1;
// "VEMCHKP2": the curve rows are not in the checkpoint but in curve.csv, appended at each
// checkpoint (so a checkpoint costs O(new rows), not O(curve): a run of 30,000 cycles, r_V0 =
// 1e-4 r_S with the default increment, spent most of its time rewriting its curve).
constexpr std::uint64_t kCheckpointMagic = 0x32504b4348454d56ULL;
constexpr std::uint64_t kCheckpointMagicV1 = 0x31504b4348454d56ULL;  // "VEMCHKP1", curve inside
constexpr std::uint64_t kPositionsMagic = 0x31534f504d4556ULL;      // "VEMPOS1"

std::string iso_now() {
  const std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

double sphere_volume(double r) { return 4.0 / 3.0 * std::numbers::pi * r * r * r; }


// Everything a resumed run needs to continue exactly where the checkpoint was taken.
struct Checkpoint {
  std::string scene_hash;
  int cycle = 0;  // last recorded cycle
  int energy_passed_at = -1;
  std::uint64_t positions_bytes = 0;
  double time = 0, kinetic_energy = 0, wall_time = 0;
  std::uint64_t steps = 0;
  vem::dem::ParticleState state;
  std::vector<vem::dem::SpringRecord> springs;
  std::uint64_t curve_rows = 0;   // rows of curve.csv that belong to this checkpoint
  std::uint64_t curve_bytes = 0;  // and its length then (header included)
};

std::string csv_header() {
  std::string h;
  for (std::size_t k = 0; k < csv_columns().size(); ++k) h += (k ? "," : "") + csv_columns()[k];
  return h + "\n";
}

// A row of curve.csv back into a record (the inverse of csv_row; doubles are written with 17
// significant digits, so they read back exactly).
CycleRecord record_from_csv(const std::string& line, const std::string& file) {
  std::vector<std::string> f;
  std::size_t at = 0;
  for (;;) {
    const std::size_t comma = line.find(',', at);
    f.push_back(line.substr(at, comma == std::string::npos ? std::string::npos : comma - at));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  if (f.size() != csv_columns().size())
    throw InputError(file + ": a row with " + std::to_string(f.size()) + " fields, expected " +
                     std::to_string(csv_columns().size()) + "; use --force to restart");
  auto d = [&](std::size_t k) { return std::strtod(f[k].c_str(), nullptr); };
  auto u = [&](std::size_t k) { return static_cast<std::uint64_t>(std::strtoull(f[k].c_str(), nullptr, 10)); };
  CycleRecord r;
  r.cycle = static_cast<int>(std::strtol(f[0].c_str(), nullptr, 10));
  r.q = d(1);
  r.cn = d(2);
  r.phi_t_nominal = d(3);
  r.phi_t_actual = d(4);
  r.strain_energy = d(5);
  r.strain_energy_dimless = d(6);
  r.kinetic_energy = d(7);
  r.unbalanced_force_ratio = d(8);
  r.max_overlap_ratio = d(9);
  r.contacts_ss = u(10);
  r.contacts_sv = u(11);
  r.contacts_vv = u(12);
  r.mechanical_cn = d(13);
  r.non_rattlers = u(14);
  r.virial_pressure = d(15);
  r.steps = u(16);
  r.t0_spent = d(17);
  r.cap_hit = f[18] == "1";
  r.stop = f[19];
  r.dt = d(20);
  r.stiffness_flags = u(21);
  r.wall_time = d(22);
  return r;
}

// Appends `text` to `path` (created when absent) and flushes it to disk; returns the new length.
std::uint64_t append_durably(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot append: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0) {
      const int e = errno;
      ::close(fd);
      throw std::runtime_error(path + ": write failed: " + std::strerror(e));
    }
    done += static_cast<std::size_t>(w);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) throw std::runtime_error(path + ": flush failed: " + std::strerror(errno));
  return static_cast<std::uint64_t>(fs::file_size(path));
}

void save_checkpoint(const std::string& path, const Checkpoint& c) {
  BinaryWriter w;
  w.u64(kCheckpointMagic);
  w.text(c.scene_hash);
  w.u64(static_cast<std::uint64_t>(c.cycle));
  w.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(c.energy_passed_at)));
  w.u64(c.positions_bytes);
  w.f64(c.time);
  w.f64(c.kinetic_energy);
  w.f64(c.wall_time);
  w.u64(c.steps);
  w.array(c.state.position);
  w.array(c.state.velocity);
  w.array(c.state.radius);
  w.array(c.state.species);
  w.array(c.state.angular_velocity);
  w.array(c.springs);
  w.u64(c.curve_rows);
  w.u64(c.curve_bytes);
  write_file_atomic(path, w.bytes());
}

Checkpoint load_checkpoint(const std::string& path) {
  BinaryReader r(read_file_bytes(path), path);
  const std::uint64_t magic = r.u64();
  if (magic == kCheckpointMagicV1)
    throw InputError(path + ": a checkpoint of an older engine (format 1); use --force to restart");
  if (magic != kCheckpointMagic) throw InputError(path + ": not a vem checkpoint");
  Checkpoint c;
  c.scene_hash = r.text();
  c.cycle = static_cast<int>(r.u64());
  c.energy_passed_at = static_cast<int>(static_cast<std::int64_t>(r.u64()));
  c.positions_bytes = r.u64();
  c.time = r.f64();
  c.kinetic_energy = r.f64();
  c.wall_time = r.f64();
  c.steps = r.u64();
  c.state.position = r.array<Vec3>();
  c.state.velocity = r.array<Vec3>();
  c.state.radius = r.array<double>();
  c.state.species = r.array<std::uint8_t>();
  c.state.angular_velocity = r.array<Vec3>();
  c.springs = r.array<vem::dem::SpringRecord>();
  c.curve_rows = r.u64();
  c.curve_bytes = r.u64();
  return c;
}

class Runner {
 public:
  Runner(const Scene& scene, const RunOptions& opt)
      : s_(scene), opt_(opt), dir_(opt.dir), r_s_(scene.structural.radius), t0_(scene.t0()),
        n_(static_cast<double>(scene.voids.count) / static_cast<double>(scene.structural.count)),
        start_(std::chrono::steady_clock::now()) {}
  ~Runner() {
    if (lock_fd_ >= 0) ::close(lock_fd_);
  }
  Runner(const Runner&) = delete;
  Runner& operator=(const Runner&) = delete;

  RunResult run() {
    prepare_folder();
    if (opt_.resume && fs::exists(path("checkpoint.bin"))) restore();
    else start_fresh();
    expand();
    return finish();
  }

 private:
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  double wall() const {
    return wall_offset_ +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  void log(const std::string& m) const {
    if (opt_.log) opt_.log(m);
  }

  void prepare_folder() {
    std::error_code ec;
    fs::create_directories(dir_ / "snapshots", ec);
    if (ec) throw InputError(opt_.dir + ": cannot create the run folder: " + ec.message());
    if (::access(dir_.c_str(), W_OK) != 0) throw InputError(opt_.dir + ": the run folder is not writable");
    // One run per folder: a second process (a study rerun while an orphaned case still runs, a
    // resume typed twice) would interleave its writes with the first's. The lock goes with the
    // process, also when it is killed.
    lock_fd_ = ::open(path(".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
      throw InputError(opt_.dir + ": in use by another vem run (it holds " + path(".lock") +
                       "); wait for it to end or stop it");
    // Finished: run.json says so (written last, atomically) and no checkpoint is left.
    bool finished = false;
    if (fs::exists(path("run.json")) && !fs::exists(path("checkpoint.bin"))) {
      try {
        std::ifstream in(path("run.json"));
        finished = nlohmann::json::parse(in).value("status", "") == "finished";
      } catch (const std::exception&) {
        finished = false;
      }
    }
    if (!opt_.force) {
      if (finished && !opt_.resume)
        throw InputError(opt_.dir + ": holds a finished run; use --force to run again into it");
      if (finished && opt_.resume)
        throw InputError(opt_.dir + ": holds a finished run: nothing to resume (use --force to rerun)");
      if (!opt_.resume && fs::exists(path("checkpoint.bin")))
        throw InputError(opt_.dir + ": holds an unfinished run; use --resume to continue it or --force to restart");
    }
    if (opt_.force && !opt_.resume) {
      for (const char* f : {"checkpoint.bin", "positions.bin", "curve.csv", "curve.json", "run.json"})
        fs::remove(path(f), ec);
      fs::remove_all(dir_ / "snapshots", ec);
      fs::create_directories(dir_ / "snapshots", ec);
    }
    // Disk space for the per-cycle positions, before hours are spent.
    const double cycles = std::ceil((s_.expansion.q_max - s_.voids.start_q) / s_.increment()) + 1;
    const double need = (s_.record.positions ? cycles * static_cast<double>(s_.structural.count) * 24.0 : 0.0) +
                        4.0 * static_cast<double>(s_.structural.count + s_.voids.count) * 64.0 + 1e6;
    struct statvfs st {};
    if (::statvfs(dir_.c_str(), &st) == 0) {
      const double free_bytes = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
      if (free_bytes < need) {
        std::ostringstream m;
        m << opt_.dir << ": not enough free disk space: about " << need / 1e6 << " MB needed (positions of "
          << cycles << " cycles), " << free_bytes / 1e6 << " MB free; set /record/positions to false or free space";
        throw InputError(m.str());
      }
    }
    write_text_atomic(path("scene.json"), scene_to_json(s_).dump(2) + "\n");
    write_run_json("running");
  }

  void start_fresh() {
    // A run killed before its first checkpoint may have left a partial curve: start it anew.
    std::error_code ec;
    fs::remove(path("curve.csv"), ec);
    fs::remove(path("curve.json"), ec);
    csv_rows_written_ = 0;
    vem::dem::Random rng(s_.seed);
    const auto cfg = engine_config(s_);
    const int m = s_.growth.steps;
    const double r0 = r_s_ / (m + 1);
    std::vector<Vec3> centres;
    std::vector<double> radii;
    place_without_overlap(cfg.box, rng, {s_.structural.count, r0, s_.placement_tries}, centres, radii,
                          "structural");
    std::vector<std::uint8_t> species(centres.size(), kStructural);
    if (s_.voids.insert == VoidInsertion::start && s_.voids.count > 0) {
      place_without_overlap(cfg.box, rng, {s_.voids.count, s_.voids.start_q * r_s_, s_.placement_tries},
                            centres, radii, "void");
      species.resize(centres.size(), kVoid);
    }
    // Relabelled along a Morton curve, each species on its own: the same placement, in an order
    // that keeps neighbours close in memory.
    order_spatially(cfg.box, centres, radii, 0, static_cast<std::size_t>(s_.structural.count));
    order_spatially(cfg.box, centres, radii, static_cast<std::size_t>(s_.structural.count), centres.size());
    vem::dem::ParticleState st;
    st.position = centres;
    st.radius = radii;
    st.species = species;
    system_ = std::make_unique<vem::dem::System>(cfg, std::move(st));
    log_engine();

    RelaxationOutcome growth_total, last;
    for (int k = 1; k <= m; ++k) {
      system_->set_species_radius(kStructural, r0 * (k + 1));
      try {
        last = relax(*system_, s_.growth.relaxation, t0_, r_s_, s_.structural.material.k_n);
      } catch (const vem::dem::NumericalBlowUp& e) {
        fail("in growth step " + std::to_string(k) + ": " + e.what() + blowup_hint());
      }
      growth_total.steps += last.steps;
      growth_total.t0_spent += last.t0_spent;
      growth_total.cap_hit = growth_total.cap_hit || last.cap_hit;
      report({"growth", k, 0.0, 0.0, rate(), -1.0, last.cap_hit});
    }
    // The grown structure must be relaxed: the last growth step must not end, by its cap or by
    // force balance, with structural overlaps above tol_delta (a jammed, stressed structure).
    // "quiet" allows the transient collisions of a cooling gas. Only structure-structure contacts
    // count: a tiny soft void (K_n 1e-4) engulfed by a growing structural particle overlaps it by
    // more than its own diameter and never balances, while the structure itself is relaxed.
    const double tol = s_.growth.relaxation.tol_delta * r_s_;
    const auto& per_pair = last.summary.max_overlap_per_pair;
    const std::size_t ns = system_->pairs().species_count();
    const double ss_overlap = per_pair.size() > kStructural * ns + kStructural
                                  ? per_pair[kStructural * ns + kStructural] : last.summary.max_overlap;
    // At the cap a structure still cooling as a gas (local damping does not slow free flight) can
    // be caught mid-collision: a structural overlap above tol_delta that stores next to no energy.
    // It is stressed only if the stored elastic energy is also above what the "quiet" rule
    // accepts (one contact at tol_delta per particle); a jammed structure stores far more.
    const double stored = vem::dem::relaxation_metrics(*system_).strain_energy;
    const double quiet = quiet_energy(*system_, s_.growth.relaxation, r_s_, s_.structural.material.k_n);
    const bool stressed = ss_overlap > tol && (last.stop == "balanced" || stored > quiet);
    if (m > 0 && (last.cap_hit || last.stop == "balanced") && stressed) {
      std::ostringstream msg;
      msg << "the structure is still stressed after growth: the last growth relaxation ended by "
          << (last.cap_hit ? "its cap (/growth/relaxation/cap)" : "force balance with overlaps left")
          << ", largest overlap " << ss_overlap / r_s_ << " r_S between structural particles (of any pair "
          << last.summary.max_overlap / r_s_ << " r_S; /growth/relaxation/tol_delta = "
          << s_.growth.relaxation.tol_delta << "), stored elastic energy " << stored / quiet
          << " times the quiet level (one contact at tol_delta per particle), unbalanced-force ratio "
          << last.summary.unbalanced_force_ratio
          << "; Phi_S " << s_.structural.volume_fraction
          << " may be above what growth without friction can reach, or /growth/relaxation/cap is too short";
      throw RunFailure(msg.str());
    }
    if (s_.voids.insert == VoidInsertion::after_growth && s_.voids.count > 0) {
      auto grown = system_->state();
      std::vector<Vec3> c = grown.position;
      std::vector<double> r = grown.radius;
      place_without_overlap(cfg.box, rng, {s_.voids.count, s_.voids.start_q * r_s_, s_.placement_tries}, c, r,
                            "void");
      order_spatially(cfg.box, c, r, grown.position.size(), c.size());
      vem::dem::ParticleState st2;
      st2.position = c;
      st2.radius = r;
      st2.species = grown.species;
      st2.species.resize(c.size(), kVoid);
      st2.velocity = grown.velocity;
      st2.velocity.resize(c.size(), Vec3{});
      const double time = system_->time();
      const auto steps = system_->step_count();
      builds_retired_ += system_->neighbors().builds();
      system_ = std::make_unique<vem::dem::System>(cfg, std::move(st2));
      system_->restore_clock(time, steps, 0.0);
    }
    open_positions(true);
    cycle_ = 0;
    record(0, growth_total.steps, growth_total.t0_spent, growth_total.cap_hit, "growth", nullptr);
    checkpoint();
  }

  void restore() {
    const Checkpoint c = load_checkpoint(path("checkpoint.bin"));
    if (c.scene_hash != scene_hash(s_))
      throw InputError(opt_.dir + ": the checkpoint belongs to another scene (hash " + c.scene_hash +
                       ", this scene " + scene_hash(s_) + "); use --force to restart");
    vem::dem::ParticleState st;
    st.position = c.state.position;
    st.velocity = c.state.velocity;
    st.radius = c.state.radius;
    st.species = c.state.species;
    st.angular_velocity = c.state.angular_velocity;
    system_ = std::make_unique<vem::dem::System>(engine_config(s_), std::move(st));
    system_->restore_clock(c.time, c.steps, c.kinetic_energy);
    invocation_first_step_ = c.steps;
    system_->import_springs(c.springs);
    // The curve up to the checkpoint: the first curve_rows rows of curve.csv (what was appended
    // after it is dropped and recomputed identically).
    {
      const std::string csv = path("curve.csv");
      if (!fs::exists(csv) || fs::file_size(csv) < c.curve_bytes)
        throw InputError(csv + ": shorter than the checkpoint expects; use --force to restart");
      fs::resize_file(csv, c.curve_bytes);
      std::ifstream in(csv);
      std::string line;
      if (!std::getline(in, line) || line + "\n" != csv_header())
        throw InputError(csv + ": not the curve this engine writes (header differs); use --force to restart");
      while (std::getline(in, line)) curve_.push_back(record_from_csv(line, csv));
      if (curve_.size() != c.curve_rows || curve_.empty() || curve_.back().cycle != c.cycle)
        throw InputError(csv + ": holds " + std::to_string(curve_.size()) + " rows, the checkpoint expects " +
                         std::to_string(c.curve_rows) + "; use --force to restart");
      csv_rows_written_ = curve_.size();
    }
    cycle_ = c.cycle;
    energy_passed_at_ = c.energy_passed_at;
    wall_offset_ = c.wall_time;
    resumed_ = true;
    // Drop what was appended after the checkpoint: it will be recomputed identically.
    if (s_.record.positions) {
      if (!fs::exists(path("positions.bin")) || fs::file_size(path("positions.bin")) < c.positions_bytes)
        throw InputError(path("positions.bin") + ": shorter than the checkpoint expects; use --force to restart");
      fs::resize_file(path("positions.bin"), c.positions_bytes);
    }
    open_positions(false);
    log("resumed at cycle " + std::to_string(cycle_) + " (q = " + std::to_string(curve_.back().q) + ")");
    log_engine();
  }

  void log_engine() {
    std::ostringstream m;
    m << "engine: kernel " << system_->kernel_name() << ", inertia " << vem::dem::to_string(s_.inertia)
      << (s_.inertia == vem::dem::InertiaKind::floor ? " (floor q " + std::to_string(s_.inertia_floor_q) + ")" : "")
      << ", dt " << system_->dt() << " s = " << system_->dt() / t0_ << " t0, box " << s_.box_edge() / r_s_ << " r_S";
    log(m.str());
  }

  void open_positions(bool fresh) {
    if (!s_.record.positions) return;
    if (fresh) {
      BinaryWriter w;
      w.u64(kPositionsMagic);
      w.u64(static_cast<std::uint64_t>(s_.structural.count));
      const auto l = system_->box().edges();
      w.f64(l.x);
      w.f64(l.y);
      w.f64(l.z);
      write_file_atomic(path("positions.bin"), w.bytes());
    }
    positions_.open(path("positions.bin"), std::ios::binary | std::ios::app);
    if (!positions_) throw InputError(path("positions.bin") + ": cannot append");
  }

  double rate() const {
    const double w = wall() - wall_offset_;
    const double steps = static_cast<double>(system_->step_count() - steps_at_start_);
    return w > 0 ? steps * static_cast<double>(system_->state().size()) / w : 0.0;
  }

  void report(const Progress& p) const {
    if (opt_.progress) opt_.progress(p);
  }

  // Records the current state as curve row `cycle` and stores the structural positions.
  void record(int cycle, std::uint64_t steps, double t0_spent, bool cap_hit, const std::string& stop,
              const vem::dem::ContactSummary* known) {
    const auto summary = known ? *known : vem::dem::summarize_contacts(*system_);
    const auto& st = system_->state();
    CycleRecord r;
    r.cycle = cycle;
    r.q = q_of(cycle);
    r.cn = vem::dem::coordination_number(st.position, st.species, system_->box(), kStructural,
                                         (1.0 + s_.record.cn_epsilon) * 2.0 * r_s_);
    r.phi_t_nominal = s_.structural.volume_fraction * (1.0 + r.q * r.q * r.q * n_);
    double solid = 0.0;
    for (double rad : st.radius) solid += sphere_volume(rad);
    r.phi_t_actual = (solid - summary.overlap_volume) / system_->box().volume();
    r.strain_energy = summary.strain_energy;
    const double n_total = static_cast<double>(st.size());
    r.strain_energy_dimless = summary.strain_energy / (n_total * s_.structural.material.k_n * r_s_ * r_s_);
    r.kinetic_energy = system_->kinetic_energy();
    r.unbalanced_force_ratio = summary.unbalanced_force_ratio;
    r.max_overlap_ratio = summary.max_overlap / r_s_;
    r.contacts_ss = summary.contacts_per_pair[0 * 2 + 0];
    r.contacts_sv = summary.contacts_per_pair[0 * 2 + 1];
    r.contacts_vv = summary.contacts_per_pair[1 * 2 + 1];
    r.mechanical_cn = summary.mechanical_coordination;
    r.non_rattlers = summary.non_rattlers;
    r.virial_pressure = summary.virial_pressure;
    r.steps = steps;
    r.t0_spent = t0_spent;
    r.cap_hit = cap_hit;
    r.stop = stop;
    r.dt = system_->dt();
    r.stiffness_flags = summary.stiffness_flags;
    r.wall_time = wall();
    curve_.push_back(r);
    if (s_.record.positions) {
      BinaryWriter w;
      w.u64(static_cast<std::uint64_t>(cycle));
      w.f64(r.q);
      for (std::size_t i = 0; i < st.size(); ++i)
        if (st.species[i] == kStructural) w.raw(&st.position[i], sizeof(Vec3));
      positions_.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size()));
      positions_.flush();
      if (!positions_) throw RunFailure(path("positions.bin") + ": write failed (disk full?)");
    }
    // Requested snapshots, the first time q reaches each value.
    for (double qs : s_.record.snapshots.q)
      if (r.q >= qs - 1e-12 && (curve_.size() < 2 || curve_[curve_.size() - 2].q < qs - 1e-12))
        write_snapshot("q_" + format_q(qs), "state at q = " + format_q(r.q), false);
    const double remaining = (s_.expansion.q_max - r.q) / s_.increment();
    const double per_cycle = curve_.size() > 1 ? (r.wall_time - curve_.front().wall_time) / static_cast<double>(curve_.size() - 1) : -1.0;
    report({"expansion", cycle, r.q, r.cn, rate(), per_cycle > 0 ? remaining * per_cycle : -1.0, cap_hit});
  }

  static std::string format_q(double q) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", q);
    return b;
  }

  double q_of(int cycle) const { return s_.voids.start_q + cycle * s_.increment(); }

  vem::protocol::Snapshot snapshot_of_state(const std::string& comment) const {
    const auto& st = system_->state();
    vem::protocol::Snapshot snap;
    snap.box = system_->box();
    snap.position = st.position;
    snap.velocity = st.velocity;
    snap.radius = st.radius;
    snap.species = st.species;
    snap.species_names = {"S", "V"};
    snap.species_density = {s_.structural.material.density, s_.voids.material.density};
    snap.comment = comment;
    return snap;
  }

  void write_snapshot(const std::string& name, const std::string& comment, bool structural_only) {
    (void)structural_only;
    const auto snap = snapshot_of_state(comment);
    write_lammps_data(path("snapshots/" + name + ".data"), snap);
    write_extended_xyz(path("snapshots/" + name + ".xyz"), snap);
    log("snapshot " + name + " written");
  }

  // A write that fails (a full disk) stops the run as a refusal: the previous checkpoint is intact
  // (checkpoint.bin is replaced atomically, curve.csv is cut back to it on resume).
  void checkpoint() {
    try {
      write_checkpoint();
    } catch (const RunFailure&) {
      throw;
    } catch (const std::runtime_error& e) {
      throw RunFailure(std::string(e.what()) + " (disk full?); the last complete checkpoint is kept: free space, then "
                       "vem run --resume " + opt_.dir);
    }
  }

  void write_checkpoint() {
    Checkpoint c;
    c.scene_hash = scene_hash(s_);
    c.cycle = cycle_;
    c.energy_passed_at = energy_passed_at_;
    c.positions_bytes = s_.record.positions ? static_cast<std::uint64_t>(fs::file_size(path("positions.bin"))) : 0;
    c.time = system_->time();
    c.kinetic_energy = system_->kinetic_energy();
    c.wall_time = wall();
    c.steps = system_->step_count();
    c.state.position = system_->state().position;
    c.state.velocity = system_->state().velocity;
    c.state.radius = system_->state().radius;
    c.state.species = system_->state().species;
    c.state.angular_velocity = system_->state().angular_velocity;
    c.springs = system_->export_springs();
    // The new rows go to curve.csv first (durably), then the checkpoint that counts them.
    std::string rows = csv_rows_written_ == 0 ? csv_header() : std::string();
    for (std::size_t k = csv_rows_written_; k < curve_.size(); ++k) rows += csv_row(curve_[k]) + "\n";
    c.curve_bytes = append_durably(path("curve.csv"), rows);
    csv_rows_written_ = curve_.size();
    c.curve_rows = curve_.size();
    save_checkpoint(path("checkpoint.bin"), c);
  }

  // What to change after a blow-up, in the scene's own keys.
  std::string blowup_hint() const {
    std::ostringstream m;
    m << " (bound: /blowup_energy = " << s_.blowup_energy << " N k_nS r_S^2; dt " << system_->dt()
      << " s from /time_step/safety = " << s_.dt_safety << " and /time_step/coordination_bound = "
      << s_.coordination_bound << ")";
    return m.str();
  }

  // On a refusal: keep the last good state where it can be inspected and the run resumed.
  [[noreturn]] void fail(const std::string& why) {
    try {
      write_curve();
      write_snapshot("failure", "state when the run stopped: " + why, false);
      write_run_json("failed: " + why);
    } catch (...) {
    }
    throw RunFailure(why + " (curve so far and the state are in " + opt_.dir +
                     (fs::exists(path("checkpoint.bin")) ? "; the last checkpoint is kept)" : "; no checkpoint yet)"));
  }

  void expand() {
    if (s_.voids.count == 0) {
      stop_reason_ = "no voids";
      return;
    }
    steps_at_start_ = system_->step_count();
    for (;;) {
      const CycleRecord& last = curve_.back();
      if (last.q >= s_.expansion.q_max - 1e-12) {
        stop_reason_ = "q_max reached";
        return;
      }
      if (s_.expansion.energy_threshold > 0) {
        if (energy_passed_at_ < 0 && last.strain_energy_dimless > s_.expansion.energy_threshold)
          energy_passed_at_ = last.cycle;
        const double q_past = (last.cycle - energy_passed_at_) * s_.increment();
        if (energy_passed_at_ >= 0 && q_past >= s_.expansion.energy_q_past - 1e-12) {
          stop_reason_ = "strain energy passed " + std::to_string(s_.expansion.energy_threshold) + " at cycle " +
                         std::to_string(energy_passed_at_) + ", then " + format_q(q_past) + " in q";
          return;
        }
      }
      const int next = cycle_ + 1;
      try {
        system_->set_species_radius(kVoid, q_of(next) * r_s_);
      } catch (const vem::dem::MinimumImageViolation& e) {
        fail(std::string("cannot grow the voids to q = ") + format_q(q_of(next)) + ": " + e.what());
      }
      RelaxationOutcome out;
      try {
        out = relax(*system_, s_.expansion.relaxation, t0_, r_s_, s_.structural.material.k_n);
      } catch (const vem::dem::NumericalBlowUp& e) {
        fail(std::string("at q = ") + format_q(q_of(next)) + ": " + e.what() + blowup_hint());
      }
      cycle_ = next;
      record(next, out.steps, out.t0_spent, out.cap_hit, out.stop, &out.summary);
      if (cycle_ % s_.checkpoint_every == 0) checkpoint();
    }
  }

  // The whole curve, at the end of a run (finished or stopped); during the run curve.csv grows at
  // each checkpoint and curve.json is not written.
  void write_curve() {
    std::string csv = csv_header();
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& r : curve_) {
      csv += csv_row(r) + "\n";
      rows.push_back(to_json(r));
    }
    write_text_atomic(path("curve.csv"), csv);
    write_text_atomic(path("curve.json"), rows.dump(1) + "\n");
  }

  void write_run_json(const std::string& status) {
    nlohmann::json j;
    j["status"] = status;
    j["scene_file"] = opt_.scene_file;
    j["scene_hash"] = scene_hash(s_);
    j["command"] = opt_.command_line;
    j["git_commit"] = opt_.build.commit;
    j["engine_version"] = opt_.build.version;
    j["compiler"] = opt_.build.compiler;
    j["threads"] = opt_.threads;
    j["machine"] = machine_description();
    j["start_time"] = start_time_;
    j["end_time"] = status == "finished" ? iso_now() : "";
    j["wall_time_s"] = wall();
    j["total_steps"] = system_ ? system_->step_count() : 0;
    j["list_builds"] = {{"count", list_builds()},
                        {"steps", system_ ? system_->step_count() - invocation_first_step_ : 0},
                        {"note", "neighbour-list builds in this invocation's steps (a resume counts from its checkpoint)"}};
    j["resumed"] = resumed_;
    j["warnings"] = opt_.warnings;
    if (system_) {
      j["engine"] = {{"kernel", system_->kernel_name()},
                     {"inertia", vem::dem::to_string(s_.inertia)},
                     {"dt_final_s", system_->dt()},
                     {"t0_s", t0_},
                     {"box_edge_m", s_.box_edge()}};
    }
    j["stop_reason"] = stop_reason_;
    if (inflection_.found)
      j["inflection_quick_estimate"] = {{"q_i", inflection_.q_i}, {"cn_i", inflection_.cn_i},
                                        {"slope", inflection_.slope},
                                        {"phi_t_i", s_.structural.volume_fraction * (1 + std::pow(inflection_.q_i, 3) * n_)},
                                        {"method", "max slope of a local linear fit over +-5 cycles"}};
    j["scene"] = scene_to_json(s_);
    write_text_atomic(path("run.json"), j.dump(2) + "\n");
  }

  RunResult finish() {
    write_curve();
    std::vector<double> q, cn;
    for (const auto& r : curve_) {
      q.push_back(r.q);
      cn.push_back(r.cn);
    }
    inflection_ = estimate_inflection(q, cn);
    write_snapshot("final", "state at the end of the run, q = " + format_q(curve_.back().q), false);
    if (s_.record.snapshots.at_inflection && inflection_.found && s_.record.positions) write_inflection_snapshot();
    positions_.close();
    write_run_json("finished");
    std::error_code ec;
    fs::remove(path("checkpoint.bin"), ec);
    RunResult res;
    res.curve = curve_;
    res.inflection = inflection_;
    res.stop_reason = stop_reason_;
    res.wall_time = wall();
    res.total_steps = system_->step_count();
    res.invocation_steps = system_->step_count() - invocation_first_step_;
    res.list_builds = list_builds();
    res.resumed = resumed_;
    return res;
  }

  // The structural particles at the recorded cycle nearest the inflection, read from positions.bin.
  void write_inflection_snapshot() {
    positions_.flush();
    BinaryReader r(read_file_bytes(path("positions.bin")), path("positions.bin"));
    r.u64();
    const auto ns = r.u64();
    r.f64(); r.f64(); r.f64();
    const auto want = static_cast<std::uint64_t>(curve_[inflection_.index].cycle);
    while (!r.at_end()) {
      const auto cycle = r.u64();
      const double q = r.f64();
      std::vector<Vec3> p(ns);
      r.raw(p.data(), ns * sizeof(Vec3));
      if (cycle != want) continue;
      vem::protocol::Snapshot snap;
      snap.box = system_->box();
      snap.position = p;
      snap.radius.assign(ns, r_s_);
      snap.species.assign(ns, kStructural);
      snap.species_names = {"S"};
      snap.species_density = {s_.structural.material.density};
      snap.comment = "structural particles at the estimated inflection, q = " + format_q(q);
      write_lammps_data(path("snapshots/inflection.data"), snap);
      write_extended_xyz(path("snapshots/inflection.xyz"), snap);
      log("snapshot inflection (q = " + format_q(q) + ") written");
      return;
    }
  }

  const Scene& s_;
  const RunOptions& opt_;
  fs::path dir_;
  double r_s_, t0_, n_;
  std::chrono::steady_clock::time_point start_;
  std::string start_time_ = iso_now();
  double wall_offset_ = 0.0;
  std::unique_ptr<vem::dem::System> system_;
  std::vector<CycleRecord> curve_;
  std::size_t csv_rows_written_ = 0;  // rows of curve_ already in curve.csv
  int lock_fd_ = -1;                  // flock on DIR/.lock while this run owns the folder
  std::ofstream positions_;
  int cycle_ = 0;
  int energy_passed_at_ = -1;
  std::uint64_t steps_at_start_ = 0;
  bool resumed_ = false;
  // Neighbour-list builds of the systems this invocation replaced (growth's, before the voids).
  std::uint64_t builds_retired_ = 0;
  std::uint64_t invocation_first_step_ = 0;  // the checkpoint's step count on a resume, else 0
  std::uint64_t list_builds() const { return builds_retired_ + (system_ ? system_->neighbors().builds() : 0); }
  std::string stop_reason_;
  InflectionEstimate inflection_;
};

}  // namespace

RunResult run_scene(const Scene& scene, const RunOptions& options) {
  Runner runner(scene, options);
  return runner.run();
}

}  // namespace vem::protocol
