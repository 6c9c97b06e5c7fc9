;; VSP: "Put a {object_type} in the {receptacle_type}."
;; Why this stops at the right time: the task is done when some object of the
;; class lies in some receptacle of the target class, and every receptacle is
;; closed again (a task finished with the fridge door open is not finished).
;; If no such object or no such receptacle is known, the goal is unreachable
;; and the planner says so: the Meta-Controller then has to explore.
(:goal
  (and
    (exists (?o - object ?r - receptacle)
      (and (objectType ?o {object_type})
           (receptacleType ?r {receptacle_type})
           (inReceptacle ?o ?r)))
    (forall (?re - receptacle)
      (not (opened ?re)))))
