# Fast Downward, from the compiled binaries inside the up-fast-downward wheel (the default planner).
# search: Fast Downward's own --search option string; an iterated(...) search with max_time is
#   anytime: it keeps improving the plan until the budget is spent and the cheapest plan is used.
# timeout: seconds for one whole call (translate + search); past it the call returns status timeout.
# memory_limit_mb: address-space limit of each planner process.
_target_: hiprl.planning.FastDownwardPlanner
search: "lazy_greedy([ff()], preferred=[ff()])"
timeout: 10.0
memory_limit_mb: 4096
