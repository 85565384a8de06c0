# Ground-truth swarm metrics, published by the world after integrating step `step`.
std_msgs/Header header
uint64 step
# area of (union of sensing discs) inside the target area minus obstacles, over the free area [0, 1]
float64 coverage
# stated bound on the numerical error of `coverage` (absolute, fraction of free area)
float64 coverage_error
# the paper's eq (13): shoelace area of the landers' convex hull, m^2 (for comparison only)
float64 eq13_area_m2
float64 mean_degree
uint16 min_degree
uint16 components
uint16 landers_live
uint16 landers_settled
uint16 landers_unresponsive
# sum over landers of path length, metres
float64 cumulative_displacement_m
# sum over landers of |F . dx|, joules
float64 cumulative_energy_j
# sum over landers of steps in which the lander moved (hops in the planar model)
uint64 hops
