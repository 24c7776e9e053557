// Never lose work: a run killed for real (SIGKILL) and resumed from its checkpoint gives the same
// curve, bit for bit (wall time aside), as the same run uninterrupted; a finished folder is
// refused without --force.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

namespace fs = std::filesystem;

namespace {

const std::string kScene = R"({
  "description": "resume test: N_S 250, n 0.5, Phi_S 0.4",
  "structural": {"count": 250, "volume_fraction": 0.4},
  "voids": {"count": 125},
  "expansion": {"q_max": 1.3, "relaxation": {"mode": "adaptive"}},
  "checkpoint_every": 5,
  "seed": 3
})";

std::string write_scene(const std::string& dir) {
  fs::create_directories(dir);
  const std::string p = dir + "/scene.in.json";
  std::ofstream(p) << kScene;
  return p;
}

int run_vem(const std::vector<std::string>& args) {
  std::string cmd = std::string(VEM_BINARY) + " run";
  for (const auto& a : args) cmd += " '" + a + "'";
  cmd += " --quiet -j 2 > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Physics columns of curve.csv (wall_time, the last column, removed).
std::vector<std::string> curve_rows(const std::string& dir) {
  std::ifstream in(dir + "/curve.csv");
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));
  return rows;
}

std::size_t lines_in(const std::string& path) {
  std::ifstream in(path);
  std::size_t n = 0;
  std::string line;
  while (std::getline(in, line)) ++n;
  return n;
}

}  // namespace

TEST(Resume, KilledRunResumesToTheSameCurve) {
  const std::string base = ::testing::TempDir() + "/resume_test";
  fs::remove_all(base);
  const std::string scene = write_scene(base);
  ASSERT_EQ(run_vem({scene, "-o", base + "/whole"}), 0);
  const auto whole = curve_rows(base + "/whole");
  ASSERT_GT(whole.size(), 100u);

  // Start the same run, kill it once a few checkpoints exist, then resume.
  const std::string dir = base + "/killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    dup2(devnull, 1);
    dup2(devnull, 2);
    execl(VEM_BINARY, VEM_BINARY, "run", scene.c_str(), "-o", dir.c_str(), "-j", "2", "--quiet", (char*)nullptr);
    _exit(127);
  }
  // curve.csv is rewritten at each checkpoint: wait for rows of the expansion (header + >= 31 rows).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (lines_in(dir + "/curve.csv") < 32 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the run finished before it could be killed";
  ASSERT_TRUE(fs::exists(dir + "/checkpoint.bin"));
  const std::size_t rows_at_kill = lines_in(dir + "/curve.csv");
  ASSERT_LT(rows_at_kill, whole.size());

  // Without --resume the unfinished folder is refused; with it the run continues.
  EXPECT_EQ(run_vem({scene, "-o", dir}), 2);
  ASSERT_EQ(run_vem({"--resume", dir}), 0);
  const auto resumed = curve_rows(dir);
  ASSERT_EQ(resumed.size(), whole.size());
  for (std::size_t k = 0; k < whole.size(); ++k) ASSERT_EQ(resumed[k], whole[k]) << "row " << k;
  EXPECT_EQ(fs::file_size(dir + "/positions.bin"), fs::file_size(base + "/whole/positions.bin"));
  EXPECT_FALSE(fs::exists(dir + "/checkpoint.bin"));

  // A finished run is not overwritten by accident, and --force reruns it.
  EXPECT_EQ(run_vem({scene, "-o", dir}), 2);
  EXPECT_EQ(run_vem({scene, "-o", dir, "--force"}), 0);
}

TEST(Resume, UnwritableOutputIsReportedBeforeWork) {
  const std::string base = ::testing::TempDir() + "/resume_unwritable";
  fs::remove_all(base);
  const std::string scene = write_scene(base);
  std::ofstream(base + "/a-file") << "x";
  EXPECT_EQ(run_vem({scene, "-o", base + "/a-file/sub"}), 2);
}
