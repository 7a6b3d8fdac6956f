// Every file in tests/spec/bad/ starts with "# expect: LINE:COLUMN: fragment";
// loading it must fail with a diagnostic at exactly that place whose
// "key_path: message" contains the fragment.
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "upright/file_io.hpp"
#include "upright/spec_loader.hpp"

namespace {

struct Expectation {
  int line = 0, column = 0;
  std::string fragment;
};

Expectation expectation_of(const std::string& text) {
  static const std::regex header(R"(^# expect: (\d+):(\d+): (.*))");
  std::smatch m;
  std::string first = text.substr(0, text.find('\n'));
  if (!std::regex_match(first, m, header)) return {};
  return {std::stoi(m[1]), std::stoi(m[2]), m[3]};
}

std::vector<std::string> corpus() {
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(UPRIGHT_BAD_SPECS_DIR))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

class BadSpec : public ::testing::TestWithParam<std::string> {};

TEST_P(BadSpec, FailsAtTheExpectedPlace) {
  const std::string path = GetParam();
  const Expectation want = expectation_of(upright::read_file(path));
  ASSERT_GT(want.line, 0) << path << " has no '# expect: LINE:COLUMN: fragment' header";
  try {
    upright::load_spec(path);
    FAIL() << path << " loaded without error";
  } catch (const upright::SpecError& e) {
    bool found = false;
    for (const auto& d : e.diagnostics()) {
      EXPECT_EQ(d.file, path);
      std::string text = d.key_path.empty() ? d.message : d.key_path + ": " + d.message;
      if (d.line == want.line && d.column == want.column && text.find(want.fragment) != std::string::npos)
        found = true;
    }
    EXPECT_TRUE(found) << path << ": no diagnostic " << want.line << ":" << want.column << ": "
                       << want.fragment << "\ngot:\n" << e.what();
  }
}

std::string test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string stem = std::filesystem::path(info.param).stem().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return stem;
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadSpec, ::testing::ValuesIn(corpus()), test_name);

TEST(BadSpecCorpus, HasAtLeastTwentyFiveCases) { EXPECT_GE(corpus().size(), 25u); }

}  // namespace
