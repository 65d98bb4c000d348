#pragma once
/// Exact reference for the tests: the Neumann Green's function of an insulating box
/// [0, Lx] x [0, Ly] x [0, Lz] (all walls zero normal current), independent of the solver.
///
/// G solves -sigma lap G = delta(x - x') - 1 / V with dG/dn = 0 on the walls (the uniform
/// sink makes the pure-Neumann problem solvable) and has zero mean over the box. It is summed as a
/// double cosine series over two axes with the exact 1D Green's function along the third ("line"
/// axis), whose terms decay like exp(-k |x - x'|): the line axis is the one where the points differ
/// most.

#include <Eigen/Core>

namespace shoal::field::testing {

/// G(x, x') [ohm] per ampere. `line_axis` = -1 picks the axis of largest separation; 0..2
/// forces one (tests compare the three expansions). The points must differ by > 1e-6 m
/// along the chosen axis. Truncation error < 1e-12 relative.
double NeumannBoxGreen(const Eigen::Vector3d& size,
                       double sigma,
                       const Eigen::Vector3d& x,
                       const Eigen::Vector3d& x_source,
                       int line_axis = -1);

/// Transfer resistance [ohm] of an emitter pair (current in at e_plus, out at e_minus) to a
/// receiver pair (phi(r_plus) - phi(r_minus)); positions relative to the box's low corner.
double NeumannBoxTransfer(const Eigen::Vector3d& size,
                          double sigma,
                          const Eigen::Vector3d& e_plus,
                          const Eigen::Vector3d& e_minus,
                          const Eigen::Vector3d& r_plus,
                          const Eigen::Vector3d& r_minus);

/// The 2D analogue for a sheet [0, Lx] x [0, Ly] of depth `depth` (in-plane current only):
/// -sigma depth lap G = delta - 1 / A, zero mean; a single cosine series along the other
/// axis with the exact 1D Green's function along `line_axis` (0 or 1; -1 = largest
/// separation). Only x, y of the points are used. [ohm] per ampere.
double NeumannSheetGreen(const Eigen::Vector2d& size,
                         double sigma,
                         double depth,
                         const Eigen::Vector3d& x,
                         const Eigen::Vector3d& x_source,
                         int line_axis = -1);

}  // namespace shoal::field::testing
