# One evaluation of the design search, from a searcher to one worker on /evolve/requests: the
# design (the genotype's values) on the protocol's scenario for `seed`. The worker measures it
# on its own copy of the experiment, which must be the one named here.
# the searcher: host name, process id and start time; replies carry it back
string client
# the worker chosen (others ignore the request)
string worker
# the searcher's number for this evaluation
uint64 job
# the searcher's build and experiment (see EvaluationWorker)
string build
string experiment
uint64 seed
# measured to the end, never cut short (a reference of the search)
bool whole
# the design: landers N, required degree D, C_cov (= C_obs, N m) and C_com (N/m)
uint16 landers
uint16 required_degree
float64 c_cov
float64 c_com
