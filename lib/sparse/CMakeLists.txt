# sparse: sparse state space (KLU, UMFPACK, Spectra), Matrix Market files, the mass chain, sparse
# loops. The only module that needs SuiteSparse.
locus_add_module(sparse DEPS core delay model frequency
                 PRIVATE_LIBS SuiteSparse::klu SuiteSparse::umfpack Threads::Threads)
