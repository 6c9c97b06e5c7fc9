;; IQA existence: "Is there a {object_type} in the room?"
;; The paper's appendix goal, with the class as a placeholder.
;; Why this stops at the right time: the answer is known to be "yes" as soon as
;; one object of the class is known, and known to be "no" only once every
;; receptacle that can hold the class has been checked (looked into, or seen
;; when it needs no opening). Everything must be closed again on the "no"
;; branch so that the agent leaves the room as it found it and OpenObject's
;; one-open-at-a-time precondition holds for whatever runs next.
(:goal
  (or
    (exists (?o - object)
      (objectType ?o {object_type}))
    (and
      (forall (?t - rtype)
        (forall (?r - receptacle)
          (or
            (not (and (canContain ?t {object_type})
                      (receptacleType ?r ?t)))
            (checked ?r))))
      (forall (?re - receptacle)
        (not (opened ?re))))))
