% tfsc.pl: the Temporal Flexible Situation Calculus model of the robot.
% Components run processes on their timelines; a process P is the fluent process(C, P, S), switched
% by the instantaneous actions start_P(..., T) and end_P(..., T). Situations are s0 (the current
% state, kept up to date by progression) and do(A, S).

:- dynamic init_time/1.       % init_time(T): time of s0
:- dynamic init_running/3.    % init_running(C, P, T0): P runs on C in s0, started at T0

init_time(0.0).

component(slam).
component(navigation).
component(vision).

% process_def(Component, Process, StartAction, EndAction, StartTime, EndTime)
process_def(slam, toposeg, start_toposeg(T0), end_toposeg(T1), T0, T1).
process_def(navigation, goto_node(N), start_goto_node(N, T0), end_goto_node(N, T1), T0, T1).
process_def(navigation, goto_pose(X, Y), start_goto_pose(X, Y, T0), end_goto_pose(X, Y, T1), T0, T1).
process_def(navigation, move(Dir, D), start_move(Dir, D, T0), end_move(Dir, D, T1), T0, T1).
process_def(navigation, explore, start_explore(T0), end_explore(T1), T0, T1).
process_def(vision, detect(Obj), start_detect(Obj, T0), end_detect(Obj, T1), T0, T1).

% process_args(Name, ArgTypes): how a process is written in requests (text arguments).
process_args(toposeg, []).
process_args(goto_node, [node]).
process_args(goto_pose, [number, number]).
process_args(move, [direction, number]).
process_args(explore, []).
process_args(detect, [object]).

starts(A, C, P, T) :- process_def(C, P, A, _, T, _).
ends(A, C, P, T) :- process_def(C, P, _, A, _, T).
action_time(A, T) :- ( starts(A, _, _, T) -> true ; ends(A, _, _, T) ).

% ---- successor-state axioms ----

% process(C, P, do(A, S)) <-> A = start_P(T) or (process(C, P, S) and not A = end_P(T'))
process(C, P, s0) :- init_running(C, P, _).
process(C, P, do(A, S)) :-
    (   starts(A, C, P, _)
    ;   process(C, P, S), \+ ends(A, C, P, _)
    ).

% started(C, P, T0, S): P runs on C in S and was started at T0.
started(C, P, T0, s0) :- init_running(C, P, T0).
started(C, P, T0, do(A, S)) :-
    (   starts(A, C, P, T0)
    ;   started(C, P, T0, S), \+ ends(A, C, P, _)
    ).

% time(S, T): the time of the last action of S.
time(s0, T) :- init_time(T).
time(do(A, _), T) :- action_time(A, T).

idle(C, S) :- component(C), \+ process(C, _, S).

% at_node(N, S): the graph node the robot is in (none when not known, e.g. after a move).
at_node(N, s0) :- robot_start_node(N).
at_node(N, do(A, S)) :-
    (   ends(A, navigation, P, _)
    ->  arrival_node(P, N)
    ;   at_node(N, S)
    ).

arrival_node(goto_node(N), N) :- !.
arrival_node(goto_pose(X, Y), N) :- nearest_node(X, Y, _, N, _), !.
arrival_node(_, none).

% ---- action preconditions ----

% poss_why(A, S, Why): Why = ok when A is possible in S, else the first condition that fails.
% Poss(start_P(T), S) <-> idle(C, S) and time(S) =< T and pre(P, S)
% Poss(end_P(T), S)   <-> process(C, P, S) and time(S) =< T
poss_why(A, S, Why) :-
    (   starts(A, C, P, T)
    ->  (   \+ finite(T) -> Why = bad_time(T)
        ;   process(C, Q, S) -> Why = busy(C, Q)
        ;   time(S, T0), T < T0 -> Why = too_early(T, T0)
        ;   pre(P, S, Why)
        )
    ;   ends(A, C, P, T)
    ->  (   \+ finite(T) -> Why = bad_time(T)
        ;   \+ process(C, P, S) -> Why = not_running(C, P)
        ;   time(S, T0), T < T0 -> Why = too_early(T, T0)
        ;   Why = ok
        )
    ;   Why = unknown_action(A)
    ).

poss(A, S) :- poss_why(A, S, ok).

% pre(P, S, Why): what the knowledge must satisfy for P to start in S.
pre(toposeg, _, ok).
pre(goto_node(N), S, Why) :-
    (   \+ node(N, _, _, _, _, _, _, _) -> Why = unknown_node(N)
    ;   at_node(M, S), M \== none, M =\= N, \+ passable(M, N), \+ reachable(M, N) -> Why = no_path(M, N)
    ;   Why = ok
    ).
pre(goto_pose(X, Y), _, Why) :-
    (   \+ (finite(X), finite(Y)) -> Why = bad_pose(X, Y)
    ;   par(max_offgraph, R), nearest_node(X, Y, _, _, D), D > R -> Why = outside_map(X, Y)
    ;   Why = ok
    ).
pre(move(Dir, D), _, Why) :-
    (   \+ memberchk(Dir, [left, right, forward, back]) -> Why = bad_direction(Dir)
    ;   \+ (finite(D), D > 0) -> Why = bad_distance(D)
    ;   par(max_move, M), D > M -> Why = too_far(D, M)
    ;   Why = ok
    ).
pre(explore, S, Why) :-
    ( process(slam, toposeg, S) -> Why = ok ; Why = requires(slam, toposeg) ).
pre(detect(Obj), _, Why) :-
    ( object(Obj, _, _, _, _, _) -> Why = ok ; Why = unknown_object(Obj) ).

% effects(+P, -Why): the expected effects of process P, once ended, against the knowledge (as the
% robot node reports it): Why = ok, or the effect that does not hold.
effects(goto_node(N), Why) :-
    (   \+ node(N, _, _, _, _, _, _, _) -> Why = unknown_node(N)
    ;   robot_node(N) -> Why = ok
    ;   robot_pose(X, Y, _), node(N, _, NX, NY, A, _, _, _), par(goal_tolerance, G),
        euclid(X, Y, NX, NY, D), D =< max(G, sqrt(A / pi)) -> Why = ok
    ;   robot_start_node(M) -> Why = not_at_node(N, M)
    ).
effects(goto_pose(X, Y), Why) :-
    (   robot_pose(RX, RY, _)
    ->  euclid(RX, RY, X, Y, D), par(goal_tolerance, G),
        ( D =< G -> Why = ok ; Why = not_at_pose(X, Y, D) )
    ;   Why = unknown_robot_position
    ).
effects(detect(Obj), Why) :-
    ( object(Obj, _, _, _, _, _) -> Why = ok ; Why = object_lost(Obj) ).
effects(move(_, _), ok).
effects(explore, ok).
effects(toposeg, ok).

% legal(+Actions, +S0, -S, -Why): do the actions in turn from S0 while each is possible;
% Why = ok, or failed(A, Reason) for the first impossible one (S is then the situation before it).
legal([], S, S, ok).
legal([A|As], S0, S, Why) :-
    poss_why(A, S0, W),
    (   W == ok -> legal(As, do(A, S0), S, Why)
    ;   S = S0, Why = failed(A, W)
    ).

% ---- progression: the executed action becomes part of s0 ----

% progress(+A, -Why): apply A to s0 when possible (Why = ok); s0 is unchanged otherwise.
progress(A, Why) :-
    poss_why(A, s0, Why),
    (   Why == ok
    ->  S = do(A, s0),
        findall(C-P-T0, started(C, P, T0, S), Running),
        action_time(A, T),
        retractall(init_running(_, _, _)), retractall(init_time(_)),
        assertz(init_time(T)),
        forall(member(C-P-T0, Running), assertz(init_running(C, P, T0)))
    ;   true
    ).

% restore_situation(+T, +Running): set s0 from a saved state; Running = [run(C, P, T0), ...].
restore_situation(T, Running) :-
    (   \+ finite(T) -> throw(kb_error(bad_time(T))) ; true ),
    forall(member(R, Running),
           (   R = run(C, P, T0), component(C), process_def(C, P, _, _, _, _), finite(T0)
           ->  true ; throw(kb_error(bad_process(R))) )),
    retractall(init_running(_, _, _)), retractall(init_time(_)),
    assertz(init_time(T)),
    forall(member(run(C, P, T0), Running), assertz(init_running(C, P, T0))).

% running(C, Ps): the processes running on component C in s0.
running(C, Ps) :- component(C), findall(P, process(C, P, s0), Ps).
