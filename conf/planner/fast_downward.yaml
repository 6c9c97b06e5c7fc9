# Fast Downward, from the compiled binaries inside the up-fast-downward wheel (the default planner).
# search: Fast Downward's own --search option string. This one is anytime: a first plan from lazy
#   greedy FF, then eager greedy and weighted A* with falling weights (FF + landmark-sum heuristics,
#   preferred operators), each phase bounded by the best plan so far.
# search_time: the anytime budget in seconds: the search is stopped then and the cheapest plan so far
#   is used (it runs on, up to timeout, while it has none). null: run the search to its end.
# timeout: seconds for one whole call (translate + search); past it the call returns status timeout.
# memory_limit_mb: address-space limit of each planner process.
# reuse_translation: keep the translated task between replans, rewrite only its initial state.
# reuse_plan: return the rest of the previous plan when the state is the one its first step leads to.
# translator: worker (one translator process kept between calls) or process (a fresh one per call).
_target_: hiprl.planning.FastDownwardPlanner
search: "let(hlm,landmark_sum(lm_rhw()),let(hff,ff(),iterated([lazy_greedy([hff],preferred=[hff]),eager_greedy([hff,hlm],preferred=[hff,hlm]),eager_wastar([hff,hlm],preferred=[hff,hlm],w=3),eager_wastar([hff,hlm],preferred=[hff,hlm],w=2),eager_wastar([hff,hlm],preferred=[hff,hlm],w=1)],repeat_last=true)))"
search_time: 2.0
timeout: 10.0
memory_limit_mb: 4096
reuse_translation: true
reuse_plan: true
translator: worker
