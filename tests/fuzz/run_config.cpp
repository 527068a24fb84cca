// A run config as `imp run` reads it - YAML with !include (against the embedded config/, so
// the fuzzer may pull in the real rig, prototype and board files) - then the checks and
// parses of every section short of opening devices: the product model (board, prototype,
// its behaviour mapping), the stages' settings and the simulated scenario.
#include "runtime/core/yaml_loader.hpp"
#include "runtime/pipeline/run_config_stages.hpp"
#include "sim_devices/scene.hpp"
#include "tests/fuzz/fuzz_input.hpp"

IMP_FUZZ_ENTRY {
  using namespace imp;
  auto config = config::parseYaml(std::string(fuzz::text(data, size)), "embedded:sim/fuzz.yaml");
  if (!config || !pipeline::checkRunConfig(*config)) return 0;
  auto product = pipeline::loadProduct(*config);
  if (!product) return 0;
  pipeline::LoopOptions options;
  if (!pipeline::configureStages(*config, *product, options)) return 0;
  if (const ParamNode* scenario = config->find("scenario")) (void)sim::Scene::build(**product, *scenario);
  return 0;
}
