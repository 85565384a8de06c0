# A `hopswarm worker`'s announcement on /evolve/workers, every half second: who it is, which
# build and experiment it serves, and how many evaluations it holds. A searcher
# (`hopswarm evolve --workers ros`) hands evaluations only to workers of its own build and
# experiment, and takes a worker silent for its liveness timeout as gone.
# unique on the domain: host name and process id
string worker
# the hopswarm version and a 64-bit digest of the worker's executable
string build
# SHA-256 of the experiment the worker evaluates: its base scenario (as TOML, model
# included), the kills and its terrain
string experiment
# evaluations it runs at once
uint32 threads
# evaluations it holds (queued or running)
uint32 busy
# evaluations it has answered since it started
uint64 served
