# io: writers (atomic files, JSON helpers, curve and margin tables); numbers are formatted by core.
locus_add_module(io DEPS core frequency PUBLIC_LIBS nlohmann_json::nlohmann_json)
