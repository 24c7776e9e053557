// The run folder is checked before any work: an output folder that cannot be created or written,
// and a disk without room for the run's positions, are refused (exit 2) at once; a disk that
// fills up during the run stops it with a message (exit 3), keeps the last checkpoint, and the
// run resumes to the same curve once space is back.
//
// As root, chmod does not stop writing, so "unwritable" is a path under a regular file, a path
// under /proc, and a read-only mount; the full disk is a small tmpfs. Mounts are made in a
// private mount namespace (unshare -m), which disappears with the command; where that is not
// allowed the tests skip and say why.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "../stability/run_child.hpp"

namespace fs = std::filesystem;
using vem::testing::run_child;
using vem::testing::read_file;

namespace {

const char* kScene = R"({
  "structural": {"count": 300, "volume_fraction": 0.4}, "voids": {"count": 150},
  "expansion": {"q_max": 1.4, "relaxation": {"mode": "adaptive"}}, "record": {"snapshots": {"at_inflection": false}},
  "checkpoint_every": 5, "seed": 1
})";

std::string setup(const std::string& name) {
  const std::string dir = vem::testing::scratch("folders_" + name);
  std::ofstream(dir + "/scene.json") << kScene;
  return dir;
}

bool can_unshare_mount() {
  if (::geteuid() != 0) return false;
  const std::string probe = vem::testing::scratch("folders_probe");
  const std::string cmd = "unshare -m sh -c 'mount -t tmpfs -o size=64k tmpfs " + probe + "' > /dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

std::vector<std::string> physics_rows(const std::string& csv) {
  std::ifstream in(csv);
  std::vector<std::string> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(line.substr(0, line.rfind(',')));  // wall_time dropped
  return rows;
}

}  // namespace

TEST(RunFolder, UnderARegularFileIsRefusedBeforeWork) {
  const std::string dir = setup("under_file");
  std::ofstream(dir + "/a-file") << "x";
  const auto r = run_child({VEM_BINARY, "run", dir + "/scene.json", "-o", dir + "/a-file/run", "--quiet"}, dir + "/vem", 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: " + dir + "/a-file/run: cannot create the run folder: ", 0), 0u) << r.err;
  EXPECT_LT(r.wall_s, 5.0);
}

TEST(RunFolder, UnderProcIsRefusedBeforeWork) {
  const std::string dir = setup("proc");
  const auto r = run_child({VEM_BINARY, "run", dir + "/scene.json", "-o", "/proc/vem-test-run", "--quiet"}, dir + "/vem", 30);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err.rfind("error: /proc/vem-test-run: cannot create the run folder: ", 0), 0u) << r.err;
}

TEST(RunFolder, ReadOnlyFolderIsRefusedBeforeWork) {
  if (!can_unshare_mount()) GTEST_SKIP() << "no private mount namespace here (needs root and unshare -m)";
  const std::string dir = setup("readonly");
  const std::string m = dir + "/ro";
  fs::create_directories(m);
  const std::string cmd = "unshare -m sh -c 'mount -t tmpfs tmpfs " + m + " && mkdir " + m + "/run && mount -o remount,ro " + m +
                          " && " + VEM_BINARY + " run " + dir + "/scene.json -o " + m + "/run --quiet; echo $? > " + dir +
                          "/rc' 2> " + dir + "/err";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read_file(dir + "/rc"), "2\n");
  EXPECT_EQ(read_file(dir + "/err"), "error: " + m + "/run: cannot create the run folder: Read-only file system\n");
}

TEST(RunFolder, TooLittleDiskSpaceIsRefusedBeforeWork) {
  if (!can_unshare_mount()) GTEST_SKIP() << "no private mount namespace here (needs root and unshare -m)";
  const std::string dir = setup("small_disk");
  const std::string m = dir + "/small";
  fs::create_directories(m);
  // 1 MiB: the positions of 280 cycles of 300 particles alone are 2 MB.
  const std::string cmd = "unshare -m sh -c 'mount -t tmpfs -o size=1M tmpfs " + m + " && " + VEM_BINARY + " run " + dir +
                          "/scene.json -o " + m + "/run --quiet; echo $? > " + dir + "/rc; ls " + m + "/run > " + dir +
                          "/files' 2> " + dir + "/err";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read_file(dir + "/rc"), "2\n");
  const std::string err = read_file(dir + "/err");
  EXPECT_EQ(err, "error: " + m + "/run: not enough free disk space: about 3.1312 MB needed (positions of 280 cycles), "
                 "1.04858 MB free; set /record/positions to false or free space\n");
  EXPECT_EQ(read_file(dir + "/files"), "snapshots\n") << "nothing but the empty snapshots folder";
}

TEST(RunFolder, DiskFullDuringTheRunStopsItAndTheRunResumesToTheSameCurve) {
  if (!can_unshare_mount()) GTEST_SKIP() << "no private mount namespace here (needs root and unshare -m)";
  const std::string dir = setup("disk_full");
  const auto whole = run_child({VEM_BINARY, "run", dir + "/scene.json", "-o", dir + "/whole", "--quiet", "-j", "1"},
                               dir + "/whole", 240);
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const std::string cmd = "unshare -m sh " BADINPUT_DIR "/disk_full.sh " VEM_BINARY " " + dir + "/scene.json " + dir +
                          "/mnt " + dir + "/out";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  if (fs::exists(dir + "/out/mount_failed")) GTEST_SKIP() << read_file(dir + "/out/mount_failed");
  const std::string err1 = read_file(dir + "/out/err1");
  EXPECT_EQ(read_file(dir + "/out/rc1"), "3\n") << err1;
  // positions.bin (each cycle) or the checkpoint (every 5 cycles), whichever write meets the full disk first
  EXPECT_NE(err1.find("write failed"), std::string::npos) << err1;
  EXPECT_NE(err1.find("(disk full?)"), std::string::npos) << err1;
  EXPECT_NE(read_file(dir + "/out/files_after_failure").find("checkpoint.bin"), std::string::npos);
  EXPECT_EQ(read_file(dir + "/out/rc2"), "0\n") << read_file(dir + "/out/err2");
  const auto a = physics_rows(dir + "/whole/curve.csv"), b = physics_rows(dir + "/out/curve.csv");
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) ASSERT_EQ(a[k], b[k]) << "row " << k;
}
