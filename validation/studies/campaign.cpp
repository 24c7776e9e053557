#include "campaign.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>

#include "case_runner.hpp"
#include "json_reader.hpp"

namespace vem::studies {

namespace fs = std::filesystem;
using vem::protocol::InputError;

namespace {

// What a resume reads, the checkpoint first: the files appended after it (curve.csv, positions.bin)
// can only be longer than the checkpoint expects, which a resume cuts back.
const char* const kUnfinishedFiles[] = {"checkpoint.bin", "scene.json", "scene.in.json", "run.json",
                                        "vem.log",        "curve.csv",  "positions.bin"};
// What the analysis reads, and the run's record of itself (no per-cycle positions).
const char* const kFinishedFiles[] = {"run.json", "scene.json", "scene.in.json", "curve.json", "curve.csv", "vem.log"};

std::uint64_t curve_rows(const fs::path& dir) {
  std::ifstream in(dir / "curve.csv");
  std::uint64_t lines = 0;
  std::string line;
  while (std::getline(in, line))
    if (!line.empty()) ++lines;
  return lines > 0 ? lines - 1 : 0;  // the header
}

// The case folders of `cases` in `root`, any engine id, each once; `absent` gets the cases with none.
std::vector<std::pair<std::string, const Case*>> folders_of(const std::vector<Case>& cases, const fs::path& root,
                                                            std::vector<std::string>& absent) {
  std::vector<std::pair<std::string, const Case*>> out;
  std::set<std::string> seen;
  for (const auto& c : cases) {
    const std::string prefix = c.scene_hash + "-";
    bool any = false;
    if (fs::is_directory(root))
      for (const auto& e : fs::directory_iterator(root)) {
        const std::string name = e.path().filename().string();
        if (!e.is_directory() || name.rfind(prefix, 0) != 0) continue;
        any = true;
        if (seen.insert(name).second) out.emplace_back(name, &c);
      }
    if (!any) absent.push_back(c.figure + " " + c.label);
  }
  return out;
}

bool in_use(const fs::path& dir) {
  if (!fs::exists(dir / ".lock")) return false;
  const int fd = ::open((dir / ".lock").c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
  ::close(fd);
  return held;
}

std::string megabytes(std::uintmax_t bytes) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", static_cast<double>(bytes) / 1e6);
  return b;
}

void copy_checked(const fs::path& from, const fs::path& to, std::uintmax_t max_bytes, CarriedCase& c) {
  const auto size = fs::file_size(from);
  if (size > max_bytes)
    throw InputError(from.string() + ": " + megabytes(size) + " MB, over the carry limit of " + megabytes(max_bytes) +
                     " MB" +
                     (from.filename() == "positions.bin"
                          ? "; set /record/positions to false in the study's preset scene to carry this run"
                          : ""));
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  c.bytes += size;
}

// Fills `tmp` with the carried files of `dir`; false when the run finished while its checkpoint
// was being copied (the caller copies it again as finished).
bool copy_state(const fs::path& dir, const fs::path& tmp, CarriedCase& c, std::uintmax_t max_bytes) {
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  c.bytes = 0;
  if (c.state == CarriedCase::State::unfinished) {
    if (!fs::exists(dir / "checkpoint.bin")) return false;
    try {
      copy_checked(dir / "checkpoint.bin", tmp / "checkpoint.bin", max_bytes, c);
    } catch (const fs::filesystem_error&) {
      return false;  // removed between the test and the copy
    }
    for (const char* f : kUnfinishedFiles)
      if (std::string(f) != "checkpoint.bin" && fs::exists(dir / f)) copy_checked(dir / f, tmp / f, max_bytes, c);
  } else {
    for (const char* f : kFinishedFiles)
      if (fs::exists(dir / f)) copy_checked(dir / f, tmp / f, max_bytes, c);
  }
  // Either way the structures written so far: a resumed run does not write again those of the q
  // it has passed.
  if (fs::is_directory(dir / "snapshots")) {
    fs::create_directories(tmp / "snapshots");
    for (const auto& e : fs::directory_iterator(dir / "snapshots"))
      if (e.is_regular_file()) copy_checked(e.path(), tmp / "snapshots" / e.path().filename(), max_bytes, c);
  }
  c.curve_rows = curve_rows(tmp);
  return true;
}

// What a folder holds that can be carried: an unfinished run (a checkpoint), a finished one, or
// neither (growing, or never started).
std::optional<CarriedCase::State> state_of(const fs::path& dir) {
  if (fs::exists(dir / "checkpoint.bin")) return CarriedCase::State::unfinished;
  if (folder_holds_finished_run(dir.string())) return CarriedCase::State::finished;
  return std::nullopt;
}

void replace(const fs::path& tmp, const fs::path& dst) {
  fs::remove_all(dst);
  fs::rename(tmp, dst);
}

}  // namespace

CarryResult save_campaign(const std::vector<Case>& cases, const std::string& cache, const std::string& into,
                          std::uintmax_t max_file_bytes) {
  CarryResult out;
  const auto folders = folders_of(cases, cache, out.absent);
  fs::create_directories(into);
  for (const auto& [name, c] : folders) {
    const fs::path dir = fs::path(cache) / name;
    CarriedCase cc;
    cc.folder = name;
    cc.label = c->figure + " " + c->label;
    const auto state = state_of(dir);
    if (!state) {
      cc.note = "no checkpoint yet (growing, or never started)";
      out.skipped.push_back(cc);
      continue;
    }
    cc.state = *state;
    const fs::path tmp = fs::path(into) / ("." + name + ".partial");
    const auto attempt = [&] {
      try {
        return copy_state(dir, tmp, cc, max_file_bytes);
      } catch (...) {
        fs::remove_all(tmp);
        throw;
      }
    };
    if (!attempt()) {
      cc.state = CarriedCase::State::finished;  // it finished while its checkpoint was read
      if (!folder_holds_finished_run(dir.string()) || !attempt()) {
        fs::remove_all(tmp);
        cc.note = "changed while being copied; save again";
        out.skipped.push_back(cc);
        continue;
      }
    }
    replace(tmp, fs::path(into) / name);
    out.carried.push_back(cc);
  }
  return out;
}

CarryResult restore_campaign(const std::vector<Case>& cases, const std::string& from, const std::string& cache) {
  CarryResult out;
  const auto folders = folders_of(cases, from, out.absent);
  fs::create_directories(cache);
  for (const auto& [name, c] : folders) {
    const fs::path src = fs::path(from) / name, dst = fs::path(cache) / name;
    CarriedCase cc;
    cc.folder = name;
    cc.label = c->figure + " " + c->label;
    const auto state = state_of(src);
    if (state) cc.state = *state;
    cc.curve_rows = curve_rows(src);
    if (!state)
      cc.note = "holds neither a finished run nor a checkpoint";
    else if (fs::exists(dst) && folder_holds_finished_run(dst.string()) && !fs::exists(dst / "checkpoint.bin"))
      cc.note = "already finished in the cache";
    else if (fs::exists(dst) && in_use(dst))
      cc.note = "in use by a running vem run";
    else if (cc.state == CarriedCase::State::unfinished && fs::exists(dst / "checkpoint.bin") &&
             curve_rows(dst) >= cc.curve_rows)
      cc.note = "the cache's run is as far or further (" + std::to_string(curve_rows(dst)) + " rows)";
    if (!cc.note.empty()) {
      out.skipped.push_back(cc);
      continue;
    }
    const fs::path tmp = fs::path(cache) / ("." + name + ".partial");
    fs::remove_all(tmp);
    fs::copy(src, tmp, fs::copy_options::recursive);
    for (const auto& e : fs::recursive_directory_iterator(tmp))
      if (e.is_regular_file()) cc.bytes += e.file_size();
    replace(tmp, dst);
    out.carried.push_back(cc);
  }
  return out;
}

}  // namespace vem::studies
