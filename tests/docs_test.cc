// The documentation (README.md and docs/): the README stays short enough to read to the end and
// names the two quick-start commands; every relative link of every page resolves (file and
// heading anchor); every docs page is reachable from the README; every generated table is marked
// with the command that regenerates it (scripts/update-docs.sh reads the marks).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace basereact {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = BASEREACT_DATA_DIR;
constexpr int kReadmeMaxLines = 250;

std::vector<std::string> ReadLines(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// README.md and every docs/*.md, relative to the root, sorted.
std::vector<fs::path> Pages() {
  std::vector<fs::path> pages = {"README.md"};
  for (const auto& entry : fs::directory_iterator(kRoot / "docs")) {
    if (entry.path().extension() == ".md") pages.push_back(fs::relative(entry.path(), kRoot));
  }
  std::sort(pages.begin() + 1, pages.end());
  return pages;
}

// The lines of a page outside fenced code blocks, with inline code spans blanked out.
std::vector<std::string> ProseLines(const fs::path& page) {
  std::vector<std::string> prose;
  bool fenced = false;
  for (std::string line : ReadLines(kRoot / page)) {
    if (line.rfind("```", 0) == 0) {
      fenced = !fenced;
      line.clear();
    }
    if (fenced) line.clear();
    prose.push_back(std::regex_replace(line, std::regex("`[^`]*`"), "``"));
  }
  return prose;
}

// GitHub's anchor of a heading: lower case, punctuation dropped (letters, digits, spaces, '-' and
// '_' kept, and non-ASCII bytes, which this check treats as letters), spaces as '-'.
std::string Anchor(const std::string& heading) {
  std::string anchor;
  for (unsigned char c : heading) {
    if (c >= 0x80 || std::isalnum(c) || c == '-' || c == '_') {
      anchor += static_cast<char>(std::tolower(c));
    } else if (c == ' ') {
      anchor += '-';
    }
  }
  return anchor;
}

// The anchors of a page's headings (outside fenced code blocks).
std::set<std::string> Anchors(const fs::path& page) {
  std::set<std::string> anchors;
  bool fenced = false;
  for (const std::string& line : ReadLines(kRoot / page)) {
    if (line.rfind("```", 0) == 0) fenced = !fenced;
    std::smatch m;
    if (fenced || !std::regex_match(line, m, std::regex("#+ +(.*)"))) continue;
    std::string text = m[1];
    text.erase(std::remove(text.begin(), text.end(), '`'), text.end());  // `code` keeps its text
    anchors.insert(Anchor(text));
  }
  return anchors;
}

struct Link {
  fs::path page;
  int line;
  std::string target;
};

// Every markdown link or image of every page whose target is not a URL.
std::vector<Link> RelativeLinks() {
  std::vector<Link> links;
  const std::regex link(R"(\]\(([^)\s]+)\))");
  for (const fs::path& page : Pages()) {
    const std::vector<std::string> lines = ProseLines(page);
    for (size_t k = 0; k < lines.size(); ++k) {
      for (std::sregex_iterator it(lines[k].begin(), lines[k].end(), link), end; it != end; ++it) {
        const std::string target = (*it)[1];
        if (target.rfind("http://", 0) == 0 || target.rfind("https://", 0) == 0 ||
            target.rfind("mailto:", 0) == 0) {
          continue;
        }
        links.push_back({page, static_cast<int>(k) + 1, target});
      }
    }
  }
  return links;
}

TEST(DocsTest, ReadmeIsShortAndNamesTheTwoQuickStartCommands) {
  const std::vector<std::string> lines = ReadLines(kRoot / "README.md");
  EXPECT_LE(static_cast<int>(lines.size()), kReadmeMaxLines)
      << "the README is for a newcomer to read to the end: move reference material to docs/";
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  EXPECT_NE(text.find("bash scripts/run.sh"), std::string::npos);
  EXPECT_NE(text.find("bash scripts/test.sh"), std::string::npos);
}

TEST(DocsTest, EveryRelativeLinkResolves) {
  const std::vector<Link> links = RelativeLinks();
  EXPECT_GT(links.size(), 20u);  // the README's list of pages alone has more
  for (const Link& link : links) {
    const size_t hash = link.target.find('#');
    const std::string file = link.target.substr(0, hash);
    const fs::path target =
        file.empty() ? kRoot / link.page : (kRoot / link.page).parent_path() / file;
    SCOPED_TRACE(link.page.string() + ":" + std::to_string(link.line) + ": " + link.target);
    ASSERT_TRUE(fs::exists(target)) << "no file " << target;
    if (hash != std::string::npos) {
      ASSERT_EQ(target.extension(), ".md") << "an anchor into a file that is not markdown";
      const std::string anchor = link.target.substr(hash + 1);
      EXPECT_EQ(Anchors(fs::relative(target, kRoot)).count(anchor), 1u)
          << "no heading with anchor '" << anchor << "' in " << target;
    }
  }
}

TEST(DocsTest, EveryDocsPageIsLinkedFromTheReadme) {
  std::set<std::string> linked;
  for (const Link& link : RelativeLinks()) {
    if (link.page == "README.md") linked.insert(link.target.substr(0, link.target.find('#')));
  }
  for (const fs::path& page : Pages()) {
    if (page == "README.md") continue;
    EXPECT_EQ(linked.count(page.generic_string()), 1u) << page << " is not linked from the README";
  }
}

TEST(DocsTest, GeneratedTablesAreMarkedWithTheirCommand) {
  // a mark: <!-- generated by `basereact SUBCOMMAND ...` (FILE, the table after "LINE") ... -->
  const std::regex mark(R"(<!-- generated by `basereact (\w+)[^`]*` \([^,]+, )"
                        R"((the table after "[^"]+"|the first table)\).*-->)");
  int marks = 0;
  for (const fs::path& page : Pages()) {
    const std::vector<std::string> lines = ReadLines(kRoot / page);
    bool fenced = false;  // an example of a mark in a code block is not a mark
    for (size_t k = 0; k < lines.size(); ++k) {
      if (lines[k].rfind("```", 0) == 0) fenced = !fenced;
      if (fenced || lines[k].rfind("<!-- generated", 0) != 0) continue;
      SCOPED_TRACE(page.string() + ":" + std::to_string(k + 1));
      EXPECT_TRUE(std::regex_match(lines[k], mark)) << "a mark scripts/update-docs.sh cannot read";
      ASSERT_LT(k + 1, lines.size());
      EXPECT_EQ(lines[k + 1].rfind("|", 0), 0u) << "a mark must be right before its table";
      ++marks;
    }
  }
  EXPECT_GE(marks, 9);  // the Section V reproduction's tables (docs/reproduction.md)
}

// Headers and source comments state contracts (what is computed, units, frames, equations,
// invariants); the history of how the code got there (an issue's number, a round of work) and
// its measurements belong in docs/ (docs/planning-cost.md, docs/planners.md, ...), where they
// can be dated and kept up to date. Every file under src/ and planners/, case-insensitive.
TEST(DocsTest, CodeCommentsCarryNoIssueOrRoundNumbers) {
  const std::regex history(R"(\b(issue|round) ?#?[0-9])", std::regex::icase);
  int files = 0;
  for (const char* dir : {"src", "planners"}) {
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / dir)) {
      if (!entry.is_regular_file()) continue;
      ++files;
      const fs::path file = fs::relative(entry.path(), kRoot);
      const std::vector<std::string> lines = ReadLines(kRoot / file);
      for (size_t k = 0; k < lines.size(); ++k) {
        std::smatch m;
        EXPECT_FALSE(std::regex_search(lines[k], m, history))
            << file.generic_string() << ":" << k + 1 << ": \"" << m.str(0) << "\" in \"" << lines[k]
            << "\": say what is meant, and put history and measurements in docs/";
      }
    }
  }
  EXPECT_GT(files, 50);  // the tree was found
}

}  // namespace
}  // namespace basereact
