# Fast Downward, from the compiled binaries inside the up-fast-downward wheel (the default planner).
# Deterministic: the same problem gives the same plan on an idle or a loaded machine.
# search: Fast Downward's own --search option string, run to its own end. The default is LAMA's first
#   iteration (lama-first): lazy greedy search with FF and landmark heuristics, ending at its first plan.
#   A time limit inside it (max_time=) is refused: it would let machine load choose the plan.
# improve_checks: the plan improver's budget, in plan checks (0: off). It reorders the plan's visits
#   to the locations it travels between and keeps only cheaper valid plans (hiprl/planning/improve.py).
# timeout: seconds for one whole call; a call past it fails with status timeout (never a partial plan).
# memory_limit_mb: address-space limit of each planner process.
# reuse_translation: keep the translated task between replans, rewrite only its initial state.
# reuse_plan: return the rest of the previous plan when the state is the one its first step leads to.
# prune_irrelevant: give the translator only the actions and effects the goal can need (the same SAS
#   task from less grounding; hiprl/planning/relevance.py).
# translator: worker (one translator process kept between calls) or process (a fresh one per call).
_target_: hiprl.planning.FastDownwardPlanner
search: "let(hlm,eval_modify_costs(landmark_sum(lm_factory=lm_reasonable_orders_hps(lm_rhw()),pref=false),cost_type=one),let(hff,eval_modify_costs(ff(),cost_type=one),lazy_greedy([hff,hlm],preferred=[hff,hlm],cost_type=one,reopen_closed=false)))"
improve_checks: 300
timeout: 10.0
memory_limit_mb: 4096
reuse_translation: true
reuse_plan: true
prune_irrelevant: true
translator: worker
