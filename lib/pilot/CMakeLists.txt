# pilot: Hess's structural model of the human pilot and the built-in scenarios.
locus_add_module(pilot DEPS core delay model)
