; Pushing with a hook (dvr): one arm grasps the hook, pushes the object once or twice with one of
; the hook's two parts against one of the object's side faces, then `final` asserts the goal pose.
; The push count is kept per object with two flags, so at most two pushes happen.
(define (domain pushing)
  (:requirements :strips :typing :negative-preconditions :conditional-effects)
  (:types tool part movable face)
  (:predicates
    (hand-empty)
    (holding ?t - tool)
    (part-of ?p - part ?t - tool)
    (usable ?p - part)
    (face-of ?f - face ?o - movable)
    (pushed-once ?o - movable)
    (pushed-twice ?o - movable)
    (at-goal ?o - movable))

  ;; @split grasp :object ?t
  (:action grasp
    :parameters (?t - tool)
    :precondition (and (hand-empty) (not (holding ?t)))
    :effect (and (holding ?t) (not (hand-empty))
                 (forall (?p - part) (when (part-of ?p ?t) (usable ?p)))))

  ;; @split push :operator ?p :object ?o ?f
  (:action push
    :parameters (?p - part ?o - movable ?f - face)
    :precondition (and (usable ?p) (face-of ?f ?o) (not (pushed-twice ?o)) (not (at-goal ?o)))
    :effect (and (pushed-once ?o)
                 (when (pushed-once ?o) (pushed-twice ?o))))

  ;; @split final :object ?o
  (:action final
    :parameters (?o - movable)
    :precondition (and (pushed-once ?o) (not (at-goal ?o)))
    :effect (at-goal ?o)))
