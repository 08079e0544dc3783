# io: every writer (atomic files, JSON helpers; curve, margin, root-locus, Pade, pole and sweep
# outputs as JSON, CSV and tables, time responses, damp tables, the merge of sweep shards, the
# paper summary); numbers are
# formatted by core.
# The analyses below it know nothing of files or JSON.
locus_add_module(io DEPS core delay frequency rootlocus scenario study paper sim
                 PUBLIC_LIBS nlohmann_json::nlohmann_json)
