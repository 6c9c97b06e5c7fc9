# ENHSP (Expressive Numeric Heuristic Search Planner), from the jar inside the up-enhsp wheel; needs java.
# options: ENHSP's own command-line flags (e.g. "-planner sat-hmrp", or "-h hadd -s gbfs").
# timeout: seconds for one call; memory_limit_mb: the JVM heap (-Xmx).
_target_: hiprl.planning.EnhspPlanner
options: "-h hadd -s gbfs"
timeout: 10.0
memory_limit_mb: 4096
