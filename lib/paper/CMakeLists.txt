# paper: the reproduction of Hess (1983): the figures' data, the claims and their checks.
locus_add_module(paper DEPS core delay pilot frequency rootlocus)
