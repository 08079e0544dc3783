# scenario: scenario files (TOML) and the model resolver: MODEL text (expression, built-in name,
# scenario file, mass-chain spec) to a ModelSource. Above pilot and sparse, whose models it builds.
locus_add_module(scenario DEPS core delay model pilot frequency sparse
                 PRIVATE_LIBS tomlplusplus::tomlplusplus)
