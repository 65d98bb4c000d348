// `shoal paper`: recompute every checkable numeric claim of the paper's Sec. II and write the
// verdict table as <dir>/paper-claims.md and <dir>/paper-claims.json (tools/paper_claims.h).
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "common/atomic_file.h"
#include "common/error.h"
#include "tools/command_registry.h"
#include "tools/paper_claims.h"

namespace {

struct PaperArgs {
  std::string output = "docs";
  shoal::tools::PaperClaimsOptions options;
};

int RunPaper(const PaperArgs& args) {
  const auto& o = args.options;
  if (o.attempts < 1 || o.attempts > 100000) {
    throw shoal::InputError(
        fmt::format("--attempts = {}; must be an integer in [1, 100000]", o.attempts));
  }
  if (o.coll_steps < 100 || o.coll_steps > 100000000) {
    throw shoal::InputError(
        fmt::format("--coll-steps = {}; must be an integer in [100, 100000000]", o.coll_steps));
  }
  if (o.transient < 100 || o.transient > 100000000) {
    throw shoal::InputError(
        fmt::format("--transient = {}; must be an integer in [100, 100000000]", o.transient));
  }
  if (args.output.empty()) throw shoal::InputError("--output = ''; must be a directory path");

  const auto claims = shoal::tools::ComputePaperClaims(o);
  const std::filesystem::path dir(args.output);
  shoal::WriteFileAtomic(dir / "paper-claims.md", shoal::tools::PaperClaimsMarkdown(claims, o));
  shoal::WriteFileAtomic(dir / "paper-claims.json", shoal::tools::PaperClaimsJson(claims, o));

  int counts[4] = {0, 0, 0, 0};
  for (const auto& c : claims) {
    ++counts[static_cast<int>(c.verdict)];
    std::printf("%-34s %s\n", c.id.c_str(), std::string(shoal::tools::ToString(c.verdict)).c_str());
  }
  std::printf("%zu claims: %d hold, %d fail, %d hold only under a stated reading, %d ambiguous\n",
              claims.size(), counts[0], counts[1], counts[2], counts[3]);
  std::printf("wrote %s and %s\n", (dir / "paper-claims.md").string().c_str(),
              (dir / "paper-claims.json").string().c_str());
  return 0;
}

static shoal::tools::CommandRegistrar reg(
    "paper",
    "Recompute the numeric claims of the paper's Sec. II and write the verdict table",
    [](CLI::App& sub) {
      auto args = std::make_shared<PaperArgs>();
      sub.add_option("-o,--output", args->output,
                     "Directory for paper-claims.md and paper-claims.json (created if missing)")
          ->capture_default_str();
      sub.add_option("--attempts", args->options.attempts,
                     "Random restarts per parameter value [1, 100000]")
          ->capture_default_str();
      sub.add_option("--coll-steps", args->options.coll_steps,
                     "Steps per fig:Coll attempt [100, 1e8]")
          ->capture_default_str();
      sub.add_option("--transient", args->options.transient,
                     "Transient steps before period classification [100, 1e8]")
          ->capture_default_str();
      sub.add_option("--seed", args->options.seed, "Seed of all random draws")
          ->capture_default_str();
      return [args]() { return RunPaper(*args); };
    });

}  // namespace
