;; IQA contains: "Is there a {object_type} in the {receptacle_type}?"
;; Why this stops at the right time: the question is about receptacles of one
;; class only, so the planner must not waste steps elsewhere. The answer is
;; "yes" once an object of the class is known to be inside a receptacle of
;; that class, and "no" once every receptacle of that class has been checked
;; and closed again. Receptacles of other classes never enter the goal.
(:goal
  (or
    (exists (?o - object ?r - receptacle)
      (and (objectType ?o {object_type})
           (receptacleType ?r {receptacle_type})
           (inReceptacle ?o ?r)))
    (and
      (forall (?r - receptacle)
        (or (not (receptacleType ?r {receptacle_type}))
            (checked ?r)))
      (forall (?re - receptacle)
        (not (opened ?re))))))
