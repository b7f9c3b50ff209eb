% tasks.pl: the task library and the plan generator.
% A task expands to a spec: sequential durative steps (processes with duration bounds), background
% processes to start, and compatibility constraints (Allen relations). The plan generator compiles
% the spec, the processes already running and the request's own constraints into a simple temporal
% network, checks it, and projects the earliest schedule through the Poss axioms from s0.
% Failures are thrown as plan_failure(Reason).

% ---- requests: task names and text arguments as in nifti_msgs/TaskRequest ----

% request_task(+Name, +Args, -Task)
request_task(Name, Args, Task) :-
    (   task_args(Name, Args, Task0) -> Task = Task0
    ;   known_task(Name) -> throw(plan_failure(bad_arguments(Name, Args)))
    ;   throw(plan_failure(unknown_task(Name)))
    ).

known_task(N) :-
    memberchk(N, [goto_node, visit_node, approach_object, go_here, move, visit_graph, explore]).

task_args(goto_node, [A], goto_node(N)) :- arg_node(A, N).
task_args(visit_node, [A], visit_node(N, distance)) :- arg_node(A, N).
task_args(visit_node, [A, C], visit_node(N, Crit)) :- arg_node(A, N), arg_word(C, Crit).
task_args(approach_object, [O], approach_object(Obj, nearest)) :- arg_name(O, Obj).
task_args(approach_object, [O, S], approach_object(Obj, Side)) :- arg_name(O, Obj), arg_word(S, Side).
task_args(go_here, [X, Y], go_here(PX, PY)) :- arg_number(X, PX), arg_number(Y, PY).
task_args(move, [D, L], move(Dir, Dist)) :- arg_word(D, Dir), arg_number(L, Dist).
task_args(visit_graph, [], visit_graph).
task_args(explore, [], explore).

arg_node(A, N) :-
    ( text_number(A, N0), integer(N0) -> N = N0 ; throw(plan_failure(bad_node_id(A))) ).
arg_number(A, X) :- ( text_number(A, X0) -> X = X0 ; throw(plan_failure(bad_number(A))) ).
arg_name(A, X) :-
    ( atom(A) -> X = A ; string(A) -> atom_string(X, A) ; throw(plan_failure(bad_name(A))) ).
arg_word(A, X) :- arg_name(A, X0), lower_text(X0, X).

% ---- task specs ----

% task_spec(+Task, -spec(Steps, Backgrounds, Compat, Notes))
% Steps = [act(Component, Process, MinDur, ExpDur, MaxDur)], run one after the other;
% Backgrounds = [bg(Component, Process)] started before the first step and left running.

task_spec(goto_node(N), spec([Act], [], [], [distance(D)])) :-
    must_be_node(N), start_node(M),
    (   M =:= N -> offset_to(N, D)
    ;   shortest_path(M, N, distance, _, D, _)
    ),
    leg(goto_node(N), D, Act).

task_spec(visit_node(N, Crit), spec(Acts, [], [], [path(Path), distance(Len)|Notes])) :-
    must_be_criterion(Crit), must_be_node(N), start_node(M),
    shortest_path(M, N, Crit, Path, Len, B),
    legs(Path, Acts),
    ( Crit == capacity -> Notes = [bottleneck(B)] ; Notes = [] ).

task_spec(approach_object(Obj, Side), spec(Acts, [], [], [approach_node(A, S), path(Path)])) :-
    (   object(Obj, _, _, _, _, _) -> true ; throw(plan_failure(unknown_object(Obj))) ),
    (   Side == nearest -> true
    ;   sides(Ss), memberchk(Side, Ss) -> true
    ;   throw(plan_failure(bad_side(Side)))
    ),
    start_node(M),
    approach_target(Obj, Side, M, A, S, Path),
    legs(Path, Legs),
    detect_act(Obj, Det), append(Legs, [Det], Acts).

task_spec(go_here(X, Y), spec([act(navigation, goto_pose(X, Y), Min, Exp, Max)], [], [],
                             [straight_line(D)])) :-
    (   nearest_node(X, Y, _, _, DN), par(max_offgraph, R), DN > R
    ->  throw(plan_failure(outside_map(X, Y)))
    ;   true
    ),
    (   robot_position(RX, RY) -> true ; throw(plan_failure(unknown_robot_position)) ),
    euclid(RX, RY, X, Y, D),
    par(detour, F), Metric is D * F,
    leg(goto_pose(X, Y), Metric, act(_, _, _, Exp, Max)),
    par(max_speed, VM), Min is D / VM.

task_spec(move(Dir, Dist), spec([act(navigation, move(Dir, Dist), Min, Exp, Max)], [], [], [])) :-
    (   memberchk(Dir, [left, right, forward, back]) -> true
    ;   throw(plan_failure(bad_direction(Dir)))
    ),
    par(max_move, MM),
    (   Dist > 0, Dist =< MM -> true ; throw(plan_failure(bad_distance(Dist))) ),
    leg(move(Dir, Dist), Dist, act(_, _, Min0, Exp0, _)),
    par(turn_s, TT),
    ( memberchk(Dir, [left, right]) -> Turns is 2 * TT ; Turns = 0 ),
    Min is Min0 + Turns / 2, Exp is Exp0 + Turns,
    par(slack, K), par(slack_s, KS), Max is Exp * K + KS.

task_spec(visit_graph, spec(Acts, [], [], [order(Order), tour_length(L), unreachable(Un)])) :-
    findall(N, region(N), Regions),
    (   Regions == [] -> throw(plan_failure(no_regions)) ; true ),
    start_node(M),
    tour(M, Regions, Order, L, Un, Preds),
    expand_tour(Order, M, Preds, Route),
    (   Route == [] -> offset_to(M, D), leg(goto_node(M), D, A0), Acts = [A0]
    ;   legs([M|Route], Acts)
    ).

task_spec(explore, spec([act(navigation, explore, 0, Exp, inf)], Bgs, [during(explore, toposeg)], [])) :-
    par(explore_s, Exp),
    ( process(slam, toposeg, s0) -> Bgs = [] ; Bgs = [bg(slam, toposeg)] ).

must_be_criterion(C) :-
    ( memberchk(C, [distance, capacity]) -> true ; throw(plan_failure(bad_criterion(C))) ).

start_node(M) :-
    robot_start_node(M0),
    ( M0 == none -> throw(plan_failure(unknown_robot_position)) ; M = M0 ).

% offset_to(+N, -D): straight line from the robot to N's centroid (0 when the pose is unknown).
offset_to(N, D) :-
    centroid(N, X, Y),
    ( robot_pose(RX, RY, _) -> euclid(RX, RY, X, Y, D) ; D = 0 ).

% approach_target(+Obj, +Side, +From, -Node, -SideUsed, -Path)
approach_target(Obj, Side, M, A, Side, Path) :-
    Side \== nearest, !,
    (   approach_node(Obj, Side, A) -> true
    ;   throw(plan_failure(no_approach_node(Obj, Side)))
    ),
    shortest_path(M, A, distance, Path, _, _).
approach_target(Obj, nearest, M, A, S, Path) :-
    findall(S0-N, approach_node(Obj, S0, N), Cands),
    (   Cands == [] -> throw(plan_failure(no_approach_node(Obj, nearest))) ; true ),
    par(min_capacity, MC),
    dijkstra(M, none, MC, D, P),
    findall(L-(S0-N), ( member(S0-N, Cands), ( N =:= M -> L = 0 ; dist_of(D, N, L) ) ), Reach),
    (   Reach == [] -> throw(plan_failure(unreachable_object(Obj))) ; true ),
    keysort(Reach, [_-(S-A)|_]),
    ( A =:= M -> Path = [M] ; path_back(P, M, A, Path) ).

detect_act(Obj, act(vision, detect(Obj), Min, Exp, Max)) :-
    par(detect_s, Exp), Min is Exp / 3, par(slack, K), par(slack_s, KS), Max is Exp * K + KS.

% leg(+Process, +Metres, -Act): duration bounds of a navigation process over a distance.
leg(P, D, act(navigation, P, Min, Exp, Max)) :-
    par(speed, V), par(max_speed, VM), par(step_s, C), par(slack, K), par(slack_s, KS),
    Min is D / VM, Exp is D / V + C, Max is Exp * K + KS.

% legs(+Path, -Acts): one goto_node per node after the first ([N] alone: drive to N's centroid).
legs([N], [A]) :- !, offset_to(N, D), leg(goto_node(N), D, A).
legs(Path, Acts) :- legs_(Path, Acts).
legs_([_], []) :- !.
legs_([A, B|Ns], [Act|Acts]) :-
    edge_between(A, B, D, _), leg(goto_node(B), D, Act), legs_([B|Ns], Acts).

% expand_tour(+Order, +Start, +Preds, -Route): the nodes driven through, leg by leg along shortest
% paths; targets already passed on an earlier leg are skipped.
expand_tour(Order, Start, Preds, Route) :-
    map_new(V0), map_put(V0, Start, t, V1),
    expand_legs(Order, Start, Preds, V1, Route).

expand_legs([], _, _, _, []).
expand_legs([T|Ts], Cur, Preds, V0, Route) :-
    (   map_get(V0, T, _)
    ->  expand_legs(Ts, Cur, Preds, V0, Route)
    ;   map_get(Preds, Cur, P), path_back(P, Cur, T, [_|Leg]),
        foldl(visit, Leg, V0, V1),
        append(Leg, Rest, Route),
        expand_legs(Ts, T, Preds, V1, Rest)
    ).
visit(N, V0, V) :- map_put(V0, N, t, V).

% ---- plan generation ----

% plan_task(+Task, +Now, +Constraints, -plan(Steps, Notes)) or throws plan_failure(Reason).
% Steps = [step(Action, ArgTexts, EarliestStart, LatestEnd)] in seconds from Now, in dispatch order.
plan_task(Task, Now, Constraints, plan(Steps, Notes)) :-
    (   finite(Now) -> true ; throw(plan_failure(bad_time(Now))) ),
    task_spec(Task, spec(Durs, Bgs, Compat, Notes)),
    activities(Durs, Bgs, Now, Acts),
    length(Acts, K), NP is 2 * K + 1,
    par(gap_s, G0),
    findall(T, ( member(release(_, T), Constraints), number(T) ), Rs), max_list([G0|Rs], Anchor),
    structure_groups(Acts, Anchor, SGroups),
    findall(g(C, Es), ( member(C, Compat), relation_edges(C, Acts, Es) ), CGroups),
    findall(g(C, Es), ( member(C, Constraints), relation_edges(C, Acts, Es) ), UGroups),
    append([SGroups, CGroups, UGroups], Groups),
    stn_solve(NP, Groups, R),
    (   R = inconsistent(Name) -> throw(plan_failure(inconsistent(Name))) ; true ),
    R = bounds(Est, Lst),
    project(Acts, Est, Now),
    plan_steps(Acts, Est, Lst, Steps).

% activities: a(I, Kind, Component, Process, Min, Max) numbered from 1; Kind = step (durative),
% start (background to start) or running(T0) (already running, started at T0 - Now).
activities(Durs, Bgs, Now, Acts) :-
    findall(a(step, C, P, Min, Max), member(act(C, P, Min, _, Max), Durs), A1),
    findall(a(start, C, P, 0, inf), member(bg(C, P), Bgs), A2),
    findall(a(running(T), C, P, 0, inf), ( init_running(C, P, T0), T is T0 - Now ), A3),
    append([A1, A2, A3], A0),
    number_acts(A0, 1, Acts).

number_acts([], _, []).
number_acts([a(K, C, P, Mi, Ma)|As], I, [a(I, K, C, P, Mi, Ma)|Bs]) :-
    I1 is I + 1, number_acts(As, I1, Bs).

points(I, S, E) :- S is 2 * I - 1, E is 2 * I.

% structure_groups(+Acts, +Anchor, -Groups): durations, the first step and the backgrounds start
% within Anchor s (gap_s, or later when a release constraint asks for it), consecutive steps follow
% each other with pauses of at most gap_s.
structure_groups(Acts, Anchor, Groups) :-
    par(gap_s, G),
    findall(Gr, ( member(A, Acts), A \= a(_, step, _, _, _, _), act_group(A, Anchor, Gr) ), Others),
    include(is_step, Acts, Steps),
    step_groups(Steps, Anchor, G, StepGroups),
    append(StepGroups, Others, Groups).

is_step(a(_, step, _, _, _, _)).

% step_groups: each step's duration, then its link to the next one (this order lets Bellman-Ford
% settle a chain in one round).
step_groups([], _, _, []).
step_groups([A|As], Anchor, G, [Gr|Grs]) :-
    act_group(A, Anchor, Gr),
    (   As = [B|_]
    ->  A = a(I, _, _, P1, _, _), B = a(J, _, _, P2, _, _),
        points(I, _, EA), points(J, SB, _), le(EA, SB, E1),
        Grs = [g(before(P1, P2), [E1, e(EA, SB, G)])|Rest]
    ;   Grs = Rest
    ),
    step_groups(As, Anchor, G, Rest).

act_group(a(I, step, _, P, Min, Max), G, g(duration(P), Es)) :- !,
    points(I, S, E), not_before(S, 0, E0), duration_edges(i(S, E), Min, Max, Ds),
    (   I =:= 1 -> not_after(S, G, E1), Es = [E0, E1|Ds] ; Es = [E0|Ds] ).
act_group(a(I, start, _, P, _, _), G, g(start(P), [E0, E1|Ds])) :- !,
    points(I, S, E), not_before(S, 0, E0), not_after(S, G, E1),
    duration_edges(i(S, E), 0, inf, Ds).
act_group(a(I, running(T), _, P, _, _), _, g(running(P), [E0, E1, E2|Ds])) :-
    points(I, S, E), not_before(S, T, E0), not_after(S, T, E1), not_before(E, 0, E2),
    duration_edges(i(S, E), 0, inf, Ds).

% relation_edges(+Constraint, +Acts, -Edges): an Allen relation between two activities (named by
% their process, the first one when several share it) or a metric constraint in seconds from Now.
relation_edges(C, Acts, Es) :-
    (   \+ ground(C) -> throw(plan_failure(bad_constraint(C)))
    ;   C =.. [R, A, B], allen_relation(R)
    ->  interval(A, Acts, IA), interval(B, Acts, IB), R2 =.. [R, IA, IB], allen(R2, Es)
    ;   C = deadline(T), finite(T)
    ->  findall(X, ( member(a(I, step, _, _, _, _), Acts), points(I, _, E), not_after(E, T, X) ), Es)
    ;   C = deadline(A, T), finite(T)
    ->  interval(A, Acts, i(_, E)), not_after(E, T, X), Es = [X]
    ;   C = release(A, T), finite(T)
    ->  interval(A, Acts, i(S, _)), not_before(S, T, X), Es = [X]
    ;   C = duration(A, Lo, Hi), finite(Lo), ( Hi == inf ; finite(Hi) )
    ->  interval(A, Acts, I), duration_edges(I, Lo, Hi, Es)
    ;   throw(plan_failure(unknown_constraint(C)))
    ).

interval(P, Acts, i(S, E)) :-
    (   member(a(I, _, _, P, _, _), Acts) -> points(I, S, E)
    ;   throw(plan_failure(unknown_activity(P)))
    ).

% project(+Acts, +Est, +Now): the earliest schedule, as start/end actions at absolute times, must
% be executable from s0. Events are ordered by time, then backgrounds first, then by step order
% (start of step i, its end, start of step i + 1, ...).
project(Acts, Est, Now) :-
    findall(Key-A, ( member(Act, Acts), act_event(Act, Est, Now, Key, A) ), Keyed),
    keysort(Keyed, Sorted), pairs_values(Sorted, Actions),
    legal(Actions, s0, _, Why),
    ( Why = failed(_, W) -> throw(plan_failure(W)) ; true ).

act_event(a(I, Kind, C, P, _, _), Est, Now, k(T, Ord), A) :-
    Kind \= running(_), points(I, S, E), process_def(C, P, SA, EA, TS, TE),
    (   Ix is S + 1, arr_get(Ix, Est, T), A = SA, TS is Now + T,
        ( Kind == start -> Ord = 0 ; Ord = S )
    ;   Kind == step, Ix is E + 1, arr_get(Ix, Est, T), A = EA, TE is Now + T, Ord = E
    ).

plan_steps(Acts, Est, Lst, Steps) :-
    findall(k(T, Rank, I)-step(Name, Args, T, L),
            ( member(a(I, Kind, _, P, _, _), Acts), Kind \= running(_),
              points(I, S, E), SI is S + 1, EI is E + 1,
              arr_get(SI, Est, T), P =.. [PName|PArgs], maplist(arg_text, PArgs, Args),
              (   Kind == step -> Name = PName, Rank = 1, arr_get(EI, Lst, L)
              ;   atom_concat(start_, PName, Name), Rank = 0, arr_get(SI, Lst, L)
              ) ),
            Keyed),
    keysort(Keyed, Sorted), pairs_values(Sorted, Steps).

arg_text(X, T) :- ( number(X) -> number_text(X, T) ; T = X ).
