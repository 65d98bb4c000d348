// `shoal check SCENE`: reads and validates a scene as `shoal run` would (every key, the
// geometry, the devices' hardware chains, the grid and the solver's memory estimate, the
// bodies the rigid-body world takes) without simulating. Exit 0 and a one-line summary when
// the scene can run, 2 with the error (file:line:col) when it cannot.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/simulation.h"
#include "tools/command_registry.h"
#include "tools/scene_args.h"

namespace shoal::tools {
namespace {

struct CheckArgs {
  std::string scene;
  std::vector<std::string> sets;
  bool quiet = false;
};

int CheckCommand(const CheckArgs& a) {
  const engine::SceneSpec scene = LoadSceneWithSets(a.scene, a.sets);
  const engine::Simulation sim(scene, engine::RunOptions{});
  if (!a.quiet) {
    const engine::Model& m = sim.model();
    std::printf("%s: ok: %dD field %dx%dx%d = %lld cells (%s), %zu bodies, %zu devices, "
                "%zu events, %ld physics steps of %g s\n",
                scene.source.c_str(), scene.field.dimension, m.field.grid.nx, m.field.grid.ny,
                m.field.grid.nz, static_cast<long long>(m.field.grid.num_cells()),
                m.field.choice.reason.c_str(), scene.bodies.size(), scene.devices.size(),
                scene.events.size(), m.steps, scene.simulation.dt);
  }
  return 0;
}

CommandRegistrar reg("check", "Validate a scene without running it (exit 0 = runs, 2 = error)",
                     [](CLI::App& sub) -> CommandRun {
                       auto args = std::make_shared<CheckArgs>();
                       sub.add_option("scene", args->scene, "Scene file (TOML)")->required();
                       sub.add_option("--set", args->sets, kSetHelp);
                       sub.add_flag("-q,--quiet", args->quiet, "no summary line");
                       return [args]() { return CheckCommand(*args); };
                     });

}  // namespace
}  // namespace shoal::tools
