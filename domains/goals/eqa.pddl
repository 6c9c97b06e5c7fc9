;; EQA: "What color is the {subject_type}?" (and where it is, what is next to it).
;; The paper's goal: the agent is looking at the object of interest if it knows
;; where it is, or it has looked through all the doorways that it has seen. In
;; the houses every piece of furniture and every doorway is a receptacle that
;; needs no opening, so going to one checks it (GotoLocation's effect): checking
;; the subject is looking at it, checking a doorway is looking through it.
;; Why this stops at the right time: once a subject is known the only way is to
;; go and look at it (the doorways no longer count: "if it knows where it is");
;; until then the planner tours the doorways it has seen, and each look through
;; one may show new doorways or the subject, which replans. With every doorway
;; seen checked and no subject in sight, nothing is left to do.
(:goal
  (or
    (exists (?r - receptacle)
      (and (receptacleType ?r {subject_type})
           (checked ?r)))
    (and
      (not (exists (?s - receptacle) (receptacleType ?s {subject_type})))
      (forall (?d - receptacle)
        (or (not (receptacleType ?d doorwaytype))
            (checked ?d))))))
