# model: transfer-function expressions (the parser), dense state space.
locus_add_module(model DEPS core delay)
