#pragma once
// Everything a run config says about the product on the desk, parsed once: the
// marker board (the desk's tags joined by the prototype's) and the prototype. The
// composition root parses it and hands the same copy to tracking, interaction,
// render, the behaviour setup and - through RigContext - the simulated devices.
#include <optional>

#include "hal/param_tree.hpp"
#include "runtime/core/product/board.hpp"
#include "runtime/core/product/prototype.hpp"

namespace imp::product {

// The RigContext key under which the composition root provides the ProductModel.
inline constexpr const char* kRigContextKey = "product";

struct ProductModel {
  // The desk's `board`, joined by the prototype's `tags`; the prototype's tags alone
  // when the config has no board; none without either.
  std::optional<Board> board;
  std::optional<Prototype> prototype;

  // A run config's `board` and `prototype` sections (both optional).
  static Result<ProductModel> parse(const ParamNode& runConfig);
};

}  // namespace imp::product
