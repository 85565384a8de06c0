# A worker's answer to one EvaluationRequest, on /evolve/replies: the run's measurements (from
# which the searcher computes the objectives), or why there are none.
uint8 STATUS_MEASURED = 0
# the design cannot be run (no room to deploy it, ...): the search scores it zero
uint8 STATUS_FAILED = 1
# the request names another build or experiment than the worker's
uint8 STATUS_REFUSED = 2
string client
uint64 job
string worker
uint8 status
# why, when not measured
string error
# the measurements (see hopswarm_design::Measurement)
uint16 landers
uint16 live
float64 coverage
float64 mean_degree
uint16 min_degree
uint16 components
uint64 settle_steps
float64 energy_j
float64 energy_per_lander_j
uint64 hops
# steps integrated (fewer than the scenario's when the run was cut short)
uint64 steps_run
# cut short as failed (its survivors stayed split): it scores zero
bool cut_short
