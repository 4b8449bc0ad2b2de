// The repository is self-contained (issue 8, Build 6): a clone has no reading room beside it, so
// no code, doc, script, case or README may point outside the repository — no parent-relative or
// absolute path into the host's shared folders, no citation of a paper by its file number in
// such a folder, and no Markdown file the repository does not have. Papers are cited by author,
// year and journal (docs/references.md); derivations the code relies on live in docs/.
// The test names every offending file and line, so it fails where a citation slips back in.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// The patterns are spelled in pieces so this file does not match itself.
const std::vector<std::pair<std::regex, std::string>>& forbidden() {
  static const std::vector<std::pair<std::regex, std::string>> f = {
      {std::regex(R"(\.\./)" "shared"), "parent-relative path to a shared folder"},
      {std::regex(R"(\.\./)" R"((reference|papers)/)"), "parent-relative path to a reading room"},
      {std::regex("/wo" "rk/"), "absolute path on the development host"},
      {std::regex(R"((^|[^A-Za-z])shared/(reference|papers))"), "path to a reading room"},
      {std::regex(R"((^|[^A-Za-z/])pap)" "ers/"), "path to a folder of papers"},
      {std::regex(R"(\b(seed|supplement|paper)s? 0[0-9][0-9]\b)", std::regex::icase),
       "paper cited by a file number, not by author, year and journal"},
  };
  return f;
}

bool scanned(const fs::path& p) {
  static const std::set<std::string> ext = {".cpp", ".hpp", ".h", ".md", ".py", ".sh", ".toml",
                                            ".txt", ".cmake", ".json", ".yml", ".yaml"};
  const std::string name = p.filename().string();
  return ext.count(p.extension().string()) > 0 || name == "CMakeLists.txt" || name == "README";
}

// Build trees, outputs and git metadata are not the product.
bool skipped_dir(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.rfind("build", 0) == 0 || n == "out" || n == ".git" || n == "__pycache__";
}

std::vector<fs::path> product_files(const fs::path& root) {
  std::vector<fs::path> files;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    if (it->is_directory() && skipped_dir(it->path())) {
      it.disable_recursion_pending();
      continue;
    }
    if (it->is_regular_file() && scanned(it->path())) files.push_back(it->path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Every line of the tree that breaks the rule, as "file:line: why: text".
std::vector<std::string> violations(const fs::path& root) {
  const auto files = product_files(root);
  std::set<std::string> md_names;  // the Markdown files the repository has
  for (const auto& f : files)
    if (f.extension() == ".md") md_names.insert(f.filename().string());
  const std::regex md_cite(R"(([A-Za-z0-9_-]+)\.md\b)");

  std::vector<std::string> out;
  for (const auto& f : files) {
    std::ifstream in(f);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const std::string where = fs::relative(f, root).string() + ":" + std::to_string(n) + ": ";
      bool hit = false;  // one report per line is enough to find it
      for (const auto& [re, why] : forbidden())
        if (!hit && std::regex_search(line, re)) {
          out.push_back(where + why + ": " + line);
          hit = true;
        }
      for (auto m = std::sregex_iterator(line.begin(), line.end(), md_cite); m != std::sregex_iterator(); ++m)
        if (!hit && !md_names.count((*m)[1].str() + ".md"))
          out.push_back(where + "cites " + (*m)[0].str() + ", which the repository does not have: " + line);
    }
  }
  return out;
}

}  // namespace

TEST(SelfContained, NoPathOrCitationOutsideTheRepository) {
  const fs::path root = FLAPSIM_SOURCE_DIR;
  ASSERT_TRUE(fs::exists(root / "CMakeLists.txt")) << root;
  const auto files = product_files(root);
  // The scan must see the tree it guards (code, docs, cases, scripts), or it proves nothing.
  ASSERT_TRUE(fs::exists(root / "docs" / "references.md"));
  ASSERT_GT(files.size(), 100u) << "the scan found too few files under " << root;
  std::string report;
  for (const auto& v : violations(root)) report += v + "\n";
  EXPECT_TRUE(report.empty()) << "references outside the repository:\n" << report;
}

// The rule catches what it is meant to catch: a temporary tree with one offending line per rule.
TEST(SelfContained, ScanNamesFileAndLineOfEachKindOfOffence) {
  const fs::path root = fs::temp_directory_path() / ("flapsim_self_contained_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  fs::remove_all(root);
  fs::create_directories(root / "docs");
  std::ofstream(root / "docs" / "docs/numerics.md") << "# ok\nSee docs/numerics.md and README.md.\n";
  std::ofstream(root / "README.md") << "fine\n";
  std::ofstream(root / "a.cpp") << "// fine\n// see ../" "shar" "ed/reference/x\n";
  std::ofstream(root / "b.toml") << "# /wo" "rk/main/cases\n";
  std::ofstream(root / "c.txt") << "Liang & Sun (seed 00" "2)\n";
  std::ofstream(root / "d.hpp") << "// flight-dynamics" ".md §2.5\n";
  const auto v = violations(root);
  fs::remove_all(root);
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].rfind("a.cpp:2:", 0), 0u) << v[0];
  EXPECT_EQ(v[1].rfind("b.toml:1:", 0), 0u) << v[1];
  EXPECT_EQ(v[2].rfind("c.txt:1:", 0), 0u) << v[2];
  EXPECT_EQ(v[3].rfind("d.hpp:1:", 0), 0u) << v[3];
}
