; Pick-and-place with two arms (dvr). Occupancy and reachability are deliberately not modelled:
; the geometric side decides them. Arms, surfaces and grasp modes are constants; a problem only
; lists its boxes. Every box always rests on a surface or is held by exactly one arm.
(define (domain pick_place)
  (:requirements :strips :typing :negative-preconditions :equality :conditional-effects)
  (:types arm box surface mode)
  (:constants
    left right - arm
    table goal - surface
    m1 m2 m3 m4 - mode)
  (:predicates
    (free ?a - arm)
    (holding ?a - arm ?b - box)
    (on ?b - box ?s - surface))

  ; The arm holds nothing; the box rests on a surface or is held by the other arm (a handover,
  ; which frees the other arm). Both cases hold whenever the arm is free, by the invariant above.
  ;; @split grasp :operator ?a ?m :object ?b
  (:action grasp
    :parameters (?a - arm ?b - box ?m - mode)
    :precondition (free ?a)
    :effect (and (holding ?a ?b)
                 (not (free ?a))
                 (forall (?s - surface) (not (on ?b ?s)))
                 (forall (?o - arm)
                   (when (and (not (= ?o ?a)) (holding ?o ?b))
                         (and (not (holding ?o ?b)) (free ?o))))))

  ;; @split place :operator ?a :object ?b ?s
  (:action place
    :parameters (?a - arm ?b - box ?s - surface)
    :precondition (holding ?a ?b)
    :effect (and (on ?b ?s) (free ?a) (not (holding ?a ?b)))))
