# study: parameter grids, sweeps (threads, shards, merge), measures and inverse queries (solve).
locus_add_module(study DEPS core delay model pilot frequency rootlocus sparse scenario io
                 PRIVATE_LIBS Threads::Threads)
