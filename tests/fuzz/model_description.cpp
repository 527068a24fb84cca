// modelDescription.xml of an FMU (tinyxml2 and our reading of FMI 2.0 on top).
#include "runtime/behavior/model_description.hpp"
#include "tests/fuzz/fuzz_input.hpp"

IMP_FUZZ_ENTRY {
  auto model = imp::behavior::parseModelDescription(imp::fuzz::text(data, size), "fuzz.fmu");
  if (!model) return 0;
  // The lookups the host makes next must hold for whatever was accepted.
  for (const auto& v : model->variables)
    if (model->find(v.name) == nullptr) std::abort();
  (void)model->outputs();
  return 0;
}
