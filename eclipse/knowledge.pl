% knowledge.pl: the planner's domain knowledge (graph, objects, robot state, parameters).
% Changed only through the update predicates below: each validates its whole batch first and
% throws kb_error(Reason) without touching the database when anything is wrong.

:- dynamic node/8.        % node(Id, Kind, X, Y, Area, Convexity, Object, Side); Kind region/approach
:- dynamic edge/4.        % edge(From, To, Distance, Capacity), asserted in both directions
:- dynamic object/6.      % object(Id, Label, Colour, X, Y, Yaw)
:- dynamic robot_pose/3.  % robot_pose(X, Y, Yaw) in the map frame
:- dynamic robot_node/1.  % robot_node(Id): the graph node the robot is in, as last reported
:- dynamic param/2.       % param(Name, Value): overrides default_param/2
:- dynamic nix/2.         % nix(Id, I): array index of node Id for the graph searches
:- dynamic nix_count/1.   % nix_count(N): indices in use (1..N)

nix_count(0).

% default_param(Name, Value): nominal figures of the robot, used for the time bounds of plans.
default_param(speed, 0.3).          % m/s, nominal driving speed (expected durations)
default_param(max_speed, 0.5).      % m/s, top speed (earliest times)
default_param(slack, 1.5).          % latest end = expected duration * slack + slack_s
default_param(slack_s, 5.0).        % s
default_param(step_s, 1.0).         % s, fixed cost of starting one navigation step
default_param(gap_s, 2.0).          % s, longest pause between two consecutive steps
default_param(turn_s, 4.0).         % s, one 90 degree turn (move left/right turn twice)
default_param(detect_s, 3.0).       % s, expected time to re-detect an object
default_param(explore_s, 300.0).    % s, expected duration of an exploration
default_param(max_move, 5.0).       % m, longest motion primitive
default_param(max_offgraph, 5.0).   % m, go_here targets at most this far from a node centroid
default_param(detour, 1.3).         % metric path length / straight line (go_here)
default_param(min_capacity, 0.0).   % m, edges narrower than this are not traversable
default_param(two_opt_rounds, 50).  % improvement rounds of the visit_graph tour
default_param(goal_tolerance, 1.0). % m, a pose or node centroid counts as reached this close

par(Name, V) :- ( param(Name, V0) -> V = V0 ; default_param(Name, V) ).

set_param(Name, V) :-
    (   \+ default_param(Name, _) -> throw(kb_error(unknown_param(Name)))
    ;   \+ (finite(V), V >= 0) -> throw(kb_error(bad_param(Name, V)))
    ;   retractall(param(Name, _)), assertz(param(Name, V))
    ).

sides([front, back, left, right]).

% ---- validation ----

check_node(T) :-
    (   T = node(Id, Kind, X, Y, A, C, O, S), integer(Id), atom(O), atom(S),
        finite(X), finite(Y), finite(A), finite(C), A >= 0, C >= 0, C =< 1
    ->  (   Kind == region, O == none, S == none -> true
        ;   Kind == approach, O \== none, sides(Ss), memberchk(S, Ss) -> true
        ;   throw(kb_error(bad_node(T)))
        )
    ;   throw(kb_error(bad_node(T)))
    ).

check_edge(T) :-
    (   T = edge(A, B, D, C), integer(A), integer(B), A =\= B,
        finite(D), finite(C), D >= 0, C >= 0
    ->  true
    ;   throw(kb_error(bad_edge(T)))
    ).

check_object(T) :-
    (   T = object(Id, L, Col, X, Y, Yaw), atom(Id), Id \== none, atom(L), atom(Col),
        finite(X), finite(Y), finite(Yaw)
    ->  true
    ;   throw(kb_error(bad_object(T)))
    ).

% no_duplicates(+Keys, +Wrap): Wrap(K) names the first key given twice.
no_duplicates(Keys, Wrap) :-
    msort(Keys, Sorted),
    (   append(_, [K, K|_], Sorted) -> E =.. [Wrap, K], throw(kb_error(E)) ; true ).

edge_key(edge(A, B, _, _), K) :- ( A < B -> K = A-B ; K = B-A ).

% edges_known(+Edges, +IdMap): both ends of every edge are nodes of IdMap (or of the database
% when IdMap = db).
edges_known([], _).
edges_known([edge(A, B, _, _)|Es], M) :-
    node_known(A, M), node_known(B, M), edges_known(Es, M).

node_known(N, db) :- !, ( node(N, _, _, _, _, _, _, _) -> true ; throw(kb_error(unknown_node(N))) ).
node_known(N, M) :- ( map_get(M, N, _) -> true ; throw(kb_error(unknown_node(N))) ).

ids_map(Nodes, M) :-
    findall(Id-t, member(node(Id, _, _, _, _, _, _, _), Nodes), Ps),
    list_to_assoc_safe(Ps, M).
list_to_assoc_safe(Ps, M) :- map_new(M0), foldl(put_pair, Ps, M0, M).
put_pair(K-V, M0, M) :- map_put(M0, K, V, M).

assert_edge(edge(A, B, D, C)) :- assertz(edge(A, B, D, C)), assertz(edge(B, A, D, C)).
retract_edge(A, B) :- retractall(edge(A, B, _, _)), retractall(edge(B, A, _, _)).

% ---- updates ----

% replace_graph(+Nodes, +Edges): the whole topological graph, as published by toposeg.
replace_graph(Nodes, Edges) :-
    maplist(check_node, Nodes), maplist(check_edge, Edges),
    findall(Id, member(node(Id, _, _, _, _, _, _, _), Nodes), Ids),
    no_duplicates(Ids, duplicate_node),
    maplist(edge_key, Edges, Keys), no_duplicates(Keys, duplicate_edge),
    ids_map(Nodes, M), edges_known(Edges, M),
    retractall(node(_, _, _, _, _, _, _, _)), retractall(edge(_, _, _, _)),
    retractall(nix(_, _)), retractall(nix_count(_)), assertz(nix_count(0)),
    forall(member(N, Nodes), ( assertz(N), arg(1, N, Id), index_node(Id) )),
    forall(member(E, Edges), assert_edge(E)),
    ( robot_node(R), \+ node(R, _, _, _, _, _, _, _) -> retractall(robot_node(_)) ; true ).

% index_node(+Id): give a node its array index (kept while the node comes and goes).
index_node(Id) :- nix(Id, _), !.
index_node(Id) :-
    retract(nix_count(N)), I is N + 1, assertz(nix_count(I)), assertz(nix(Id, I)).

% upsert_nodes(+Nodes): add nodes or replace those with the same id (their edges stay).
upsert_nodes(Nodes) :-
    maplist(check_node, Nodes),
    findall(Id, member(node(Id, _, _, _, _, _, _, _), Nodes), Ids),
    no_duplicates(Ids, duplicate_node),
    forall(member(N, Nodes),
           ( arg(1, N, Id), retractall(node(Id, _, _, _, _, _, _, _)), assertz(N), index_node(Id) )).

% remove_nodes(+Ids): remove nodes with their edges.
remove_nodes(Ids) :-
    forall(member(Id, Ids), node_known(Id, db)),
    forall(member(Id, Ids),
           ( retractall(node(Id, _, _, _, _, _, _, _)),
             retractall(edge(Id, _, _, _)), retractall(edge(_, Id, _, _)) )),
    ( robot_node(R), memberchk(R, Ids) -> retractall(robot_node(_)) ; true ).

% upsert_edges(+Edges): add edges or replace those between the same two nodes.
upsert_edges(Edges) :-
    maplist(check_edge, Edges),
    maplist(edge_key, Edges, Keys), no_duplicates(Keys, duplicate_edge),
    edges_known(Edges, db),
    forall(member(edge(A, B, D, C), Edges), ( retract_edge(A, B), assert_edge(edge(A, B, D, C)) )).

% remove_edges(+Pairs): Pairs = [A-B, ...].
remove_edges(Pairs) :-
    forall(member(A-B, Pairs),
           ( edge(A, B, _, _) -> true ; throw(kb_error(unknown_edge(A, B))) )),
    forall(member(A-B, Pairs), retract_edge(A, B)).

% upsert_objects(+Objects): add localized objects or replace those with the same id.
upsert_objects(Objects) :-
    maplist(check_object, Objects),
    findall(Id, member(object(Id, _, _, _, _, _), Objects), Ids),
    no_duplicates(Ids, duplicate_object),
    forall(member(O, Objects),
           ( arg(1, O, Id), retractall(object(Id, _, _, _, _, _)), assertz(O) )).

remove_objects(Ids) :-
    forall(member(Id, Ids),
           ( object(Id, _, _, _, _, _) -> true ; throw(kb_error(unknown_object(Id))) )),
    forall(member(Id, Ids), retractall(object(Id, _, _, _, _, _))).

% set_robot(+X, +Y, +Yaw, +Node): pose (none, none, none when unknown) and node (none when unknown).
set_robot(X, Y, Yaw, Node) :-
    (   X == none, Y == none, Yaw == none -> Pose = none
    ;   finite(X), finite(Y), finite(Yaw) -> Pose = robot_pose(X, Y, Yaw)
    ;   throw(kb_error(bad_pose(X, Y, Yaw)))
    ),
    (   Node == none -> true
    ;   integer(Node) -> node_known(Node, db)
    ;   throw(kb_error(bad_node_id(Node)))
    ),
    retractall(robot_pose(_, _, _)), retractall(robot_node(_)),
    ( Pose == none -> true ; assertz(Pose) ),
    ( Node == none -> true ; assertz(robot_node(Node)) ).

% ---- derived knowledge ----

region(N) :- node(N, region, _, _, _, _, _, _).
approach_node(Obj, Side, N) :- node(N, approach, _, _, _, _, Obj, Side).
centroid(N, X, Y) :- node(N, _, X, Y, _, _, _, _).

% nearest_node(+X, +Y, +Kind, -N, -D): the node (of Kind, or any when Kind is unbound) whose
% centroid is nearest to (X, Y), and that distance; fails on an empty graph.
nearest_node(X, Y, Kind, N, D) :-
    findall(D2-Id, ( node(Id, Kind, NX, NY, _, _, _, _), D2 is (NX - X)**2 + (NY - Y)**2 ), Ps),
    Ps \== [], keysort(Ps, [Best-N|_]), D is sqrt(Best).

% robot_position(-X, -Y): the robot's pose, else the centroid of its node.
robot_position(X, Y) :- robot_pose(X, Y, _), !.
robot_position(X, Y) :- robot_node(N), centroid(N, X, Y).

% robot_start_node(-N): the node the robot is in (reported, else nearest to its pose), or none.
robot_start_node(N) :- robot_node(N), node(N, _, _, _, _, _, _, _), !.
robot_start_node(N) :- robot_pose(X, Y, _), nearest_node(X, Y, _, N, _), !.
robot_start_node(none).

euclid(X1, Y1, X2, Y2, D) :- D is sqrt((X2 - X1)**2 + (Y2 - Y1)**2).
