#pragma once
// Factories of the Riccati backends, one per backend file; the registry in riccati_solver.cpp
// lists them. A new backend is one file defining its final class and factory, plus one line here
// and one in the registry table.
#include <memory>

#include "solvers/riccati_solver.hpp"

namespace sdre::detail {
std::unique_ptr<RiccatiSolver> make_schur_riccati_solver(const RiccatiSettings& settings);
std::unique_ptr<RiccatiSolver> make_newton_kleinman_riccati_solver(const RiccatiSettings& settings);
std::unique_ptr<RiccatiSolver> make_ipopt_lmi_riccati_solver(const RiccatiSettings& settings);
}  // namespace sdre::detail
