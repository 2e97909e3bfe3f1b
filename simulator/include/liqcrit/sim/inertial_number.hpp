// The inertial number of a sheared granular layer:
//
//   I = gamma_dot * d * sqrt(rho_s / sigma_n)
//
// gamma_dot (1/s): shear rate; d (m): mean grain diameter; rho_s (kg/m^3): grain density;
// sigma_n (Pa): normal stress. I (dimensionless) is the ratio of the time a grain takes to fall
// into a hole under the confining pressure, d sqrt(rho_s / sigma_n), to the shear time
// 1 / gamma_dot. I < 1e-3 is the quasi-static regime, 1e-3 < I < 0.1 the dense inertial one.
// In 2D the grains are discs of mass rho_s pi d^2 / 4 per unit depth and sigma_n a force per
// unit length over a length, so the same formula holds with the 2D density and stress.
//
// References: GDR MiDi, "On dense granular flows", Eur. Phys. J. E 14, 341-365 (2004);
// F. da Cruz, S. Emam, M. Prochnow, J.-N. Roux, F. Chevoir, "Rheophysics of dense granular
// materials: discrete simulation of plane shear flows", Phys. Rev. E 72, 021309 (2005).
//
// Which gamma_dot a run reports (docs/simulator.md "Velocity profile and wall slip"):
//   nominal:   V / H, the top wall's velocity over the distance between the wall centre lines;
//   bulk:      the least-squares slope d<v_x>/dz of the measured profile over its middle half;
//   near wall: the slope between the first two free rows next to each wall.
#pragma once

namespace liqcrit::sim {

// I for shear rate `shearRate` (1/s, its magnitude is used), grain diameter `diameter` (m),
// grain density `density` (kg/m^3) and normal stress `normalStress` (Pa, > 0).
double inertialNumber(double shearRate, double diameter, double density, double normalStress);

}  // namespace liqcrit::sim
