# sim: discretisation, time-domain simulation of pilot/vehicle loops, describing functions.
locus_add_module(sim DEPS core model pilot)
