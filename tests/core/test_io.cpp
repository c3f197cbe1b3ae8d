// write_atomic, checksums and the bounds-checked binary reader.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <fstream>
#include <thread>

#include "mdp/io.hpp"
#include "test_util.hpp"

using namespace mdp;
using mdp::test::error_of;
using mdp::test::TempDir;

TEST(WriteAtomic, WritesReplacesAndLeavesNoTemporaryFiles) {
  TempDir dir;
  const auto f = dir / "sub/dir/out.bin";
  write_atomic(f, "first");
  EXPECT_EQ(read_file(f), "first");
  std::string big(1 << 20, 'x');
  big[12345] = '\0';
  write_atomic(f, big);
  EXPECT_EQ(read_file(f), big);
  write_atomic(f, "");
  EXPECT_EQ(read_file(f), "");
  int files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir.path()))
    if (e.is_regular_file()) ++files;
  EXPECT_EQ(files, 1);
}

TEST(WriteAtomic, FailureKeepsTheOldContent) {
  TempDir dir;
  const auto f = dir / "keep.txt";
  write_atomic(f, "old");
  std::filesystem::create_directory(dir / "target_is_a_dir");
  std::ofstream(dir / "target_is_a_dir" / "x") << "x";  // a non-empty directory cannot be replaced by a file
  EXPECT_THROW(write_atomic(dir / "target_is_a_dir", "new"), Error);
  EXPECT_EQ(read_file(f), "old");
  if (::geteuid() != 0) {  // root may write anywhere
    ::chmod(dir.path().c_str(), 0500);
    EXPECT_NE(error_of([&] { write_atomic(f, "new"); }).find("cannot write"), std::string::npos);
    ::chmod(dir.path().c_str(), 0700);
    EXPECT_EQ(read_file(f), "old");
  }
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    if (e.is_regular_file()) ++files;
  EXPECT_EQ(files, 1);  // no temporary file left behind
}

TEST(WriteAtomic, ConcurrentWritersNeverInterleave) {
  TempDir dir;
  const auto f = dir / "shared.bin";
  const int writers = 4, rounds = mdp::test::sanitized() ? 10 : 40;
  std::vector<std::thread> pool;
  for (int w = 0; w < writers; ++w)
    pool.emplace_back([&, w] {
      const std::string content(200000, static_cast<char>('a' + w));
      for (int r = 0; r < rounds; ++r) write_atomic(f, content);
    });
  std::atomic<bool> torn{false};
  std::thread reader([&] {
    for (int i = 0; i < 200; ++i) {
      std::error_code ec;
      if (!std::filesystem::exists(f, ec)) continue;
      const std::string s = read_file(f);
      if (s.size() != 200000 || s.find_first_not_of(s[0]) != std::string::npos) torn = true;
    }
  });
  for (auto& t : pool) t.join();
  reader.join();
  EXPECT_FALSE(torn.load());
  const std::string s = read_file(f);
  ASSERT_EQ(s.size(), 200000u);
  EXPECT_EQ(s.find_first_not_of(s[0]), std::string::npos);
}

TEST(ReadFile, MissingFileIsAnError) {
  EXPECT_EQ(error_of([] { read_file("/nonexistent/file"); }), "/nonexistent/file: cannot open file");
}

TEST(Checksums, KnownValues) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926u);  // the CRC-32/IEEE check value
  EXPECT_EQ(crc32(""), 0u);
  EXPECT_EQ(fnv1a(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a("a"), 0xaf63dc4c8601ec8cULL);  // FNV-1a 64 test vector
}

TEST(Binary, RoundTrip) {
  BinaryWriter w;
  w.put<std::uint32_t>(0xdeadbeef);
  w.put<double>(-1.5);
  w.put_string("policy");
  const std::vector<double> a{1, 2, 3};
  w.put_array<double>(a);
  BinaryReader r(w.bytes(), "p.bin");
  EXPECT_EQ(r.get<std::uint32_t>("magic"), 0xdeadbeefu);
  EXPECT_EQ(r.get<double>("x"), -1.5);
  EXPECT_EQ(r.get_string("name"), "policy");
  EXPECT_EQ(r.get_array<double>("weights", 10), a);
  EXPECT_EQ(r.remaining(), 0u);
}

TEST(Binary, EveryTruncationIsAnErrorNamingTheFileAndField) {
  BinaryWriter w;
  w.put<std::uint32_t>(7);
  w.put_string("abc");
  const std::vector<double> a{1, 2, 3, 4};
  w.put_array<double>(a);
  const std::string full = w.bytes();
  for (std::size_t n = 0; n < full.size(); ++n) {
    const std::string part = full.substr(0, n);
    BinaryReader r(part, "cut.bin");
    const std::string msg = error_of([&] {
      r.get<std::uint32_t>("version");
      r.get_string("name");
      r.get_array<double>("weights", 100);
    });
    EXPECT_EQ(msg.rfind("cut.bin: corrupt or incompatible file (", 0), 0u) << n;
    EXPECT_NE(msg.find("file is truncated"), std::string::npos) << n << ": " << msg;
    const char* field = n < 4 ? "version" : n < 15 ? "name" : "weights";
    EXPECT_NE(msg.find(field), std::string::npos) << n << ": " << msg;
  }
}

TEST(Binary, HugeCountsAndLengthsAreRefusedBeforeAllocating) {
  BinaryWriter w;
  w.put<std::uint64_t>(~0ULL);
  BinaryReader r(w.bytes(), "big.bin");
  EXPECT_EQ(error_of([&] { r.get_array<double>("weights", 1000); }),
            "big.bin: corrupt or incompatible file (weights: count out of range)");
  BinaryReader s(w.bytes(), "big.bin");
  EXPECT_EQ(error_of([&] { s.get_string("name"); }),
            "big.bin: corrupt or incompatible file (name: length out of range)");
  // In range but longer than the file: truncated, not a huge allocation.
  BinaryWriter v;
  v.put<std::uint64_t>(999);
  BinaryReader t(v.bytes(), "short.bin");
  EXPECT_NE(error_of([&] { t.get_array<double>("weights", 1000); }).find("file is truncated"), std::string::npos);
}
