#pragma once
// Every material law of the solver, and the one switch that turns MaterialParams::kind into a
// law struct (material.hpp describes the contract and what a new law needs).
#include "kernels/material.hpp"
#include "kernels/mooney_rivlin.hpp"
#include "kernels/neo_hookean.hpp"

namespace cf {

/// Calls fn(law) with the law struct selected by m.kind, built from m; returns what fn returns.
template <class Fn>
decltype(auto) with_material_law(const MaterialParams& m, Fn&& fn) {
  switch (m.kind) {
    case MaterialLaw::MooneyRivlin:
      return fn(MooneyRivlin::from(m));
    case MaterialLaw::NeoHookean:
      break;
  }
  return fn(NeoHookean::from(m));
}

}  // namespace cf
