// surfcast diff A B [-o DIFF]: the image comparison of the reference-image tests, for users'
// own regression pipelines. Exit 0 when the images match within the thresholds, 1 when they
// differ, 2/3 for bad input and unreadable files.
#include "app/commands.h"
#include "app/exit_codes.h"
#include "core/image_compare.h"
#include "io/image_io.h"

#include <cstdio>

namespace sc::app {
namespace {

class DiffCommand : public Command {
public:
  explicit DiffCommand(CLI::App& parent) {
    m_sub = parent.add_subcommand("diff",
                                  "Compare two images (idiff's -fail, -failpercent, -hardfail); exit 1 if they differ");
    m_sub->add_option("a", m_a, "First image")->required();
    m_sub->add_option("b", m_b, "Second image")->required();
    m_sub->add_option("-o,--output", m_output, "Write a difference image (x8) here");
    m_sub->add_option("--fail", m_options.fail, "Largest channel difference a pixel may have (0..1)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    m_sub->add_option("--failpercent", m_options.failPercent, "Percent of pixels allowed over --fail")
        ->check(CLI::Range(0.0, 100.0))
        ->capture_default_str();
    m_sub->add_option("--hardfail", m_options.hardFail, "Fail if any pixel differs by more than this (0..1; 1: no cap)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
  }

  int run() override {
    const Image a = io::readImage(m_a);
    const Image b = io::readImage(m_b);
    const CompareResult r = compareImages(a, b, m_options);
    if (!r.sizesMatch) {
      std::printf("FAILURE: sizes differ: %s is %dx%d, %s is %dx%d\n", m_a.c_str(), a.width, a.height, m_b.c_str(),
                  b.width, b.height);
      return kExitDifferent;
    }
    if (!m_output.empty()) io::writeImage(m_output, differenceImage(a, b), {});
    std::printf("%s: max difference %.5f at (%d, %d), mean %.6f, %lld pixels (%.3f%%) over %.5f\n",
                r.passed ? "PASS" : "FAILURE", r.maxDifference, r.worstX, r.worstY, r.meanDifference, r.failing,
                r.failingPercent, m_options.fail);
    return r.passed ? kExitOk : kExitDifferent;
  }

private:
  std::string m_a, m_b, m_output;
  CompareOptions m_options;
};

} // namespace

std::unique_ptr<Command> makeDiffCommand(CLI::App& parent) { return std::make_unique<DiffCommand>(parent); }

} // namespace sc::app
