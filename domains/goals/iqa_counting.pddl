;; IQA counting: "How many {object_type}s are in the room?"
;; Why this stops at the right time: unlike existence, finding one object (or
;; two, or three) settles nothing, since another may hide in a receptacle not
;; yet looked into. The count is known only when every receptacle that can
;; hold the class has been checked; so there is no early-exit branch, only
;; "all capable receptacles checked, all closed again".
(:goal
  (and
    (forall (?t - rtype)
      (forall (?r - receptacle)
        (or
          (not (and (canContain ?t {object_type})
                    (receptacleType ?r ?t)))
          (checked ?r))))
    (forall (?re - receptacle)
      (not (opened ?re)))))
