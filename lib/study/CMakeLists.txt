# study: parameter grids, sweeps (threads, shards), measures and inverse queries (solve). Its
# outputs (CSV, JSON, the merge of shards) are written by io (locus/io/study_io.hpp).
locus_add_module(study DEPS core delay model pilot frequency rootlocus sparse scenario
                 PRIVATE_LIBS Threads::Threads)
