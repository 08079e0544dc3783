# delay: Pade approximants (any order, in x = sT), sums of delayed terms and their Pade forms.
locus_add_module(delay DEPS core)
