% graph.pl: search over the topological graph (edge/4 facts, both directions, indexed on From).

passable(A, B) :- par(min_capacity, M), edge(A, B, _, C), C >= M, !.

% Searches keep per-node values in arrays indexed by nix/2 (node id -> index, see knowledge.pl).

% dijkstra(+Src, +Dst, +MinCap, -Dist, -Pred): shortest distances from Src over edges at least
% MinCap wide; stops once Dst is settled (Dst = none: the whole component). Dist and Pred are
% arrays by node index (distance or inf; predecessor id or none); read them with dist_of/3 and
% path_back/4.
dijkstra(Src, Dst, MinCap, D, P) :-
    nix_count(N), arr_new(N, inf, D), arr_new(N, none, P),
    nix(Src, SI), arr_set(SI, D, 0),
    pq_new(Q0), pq_push(Q0, 0, Src, Q1),
    dij_loop(Q1, Dst, MinCap, D, P).

dij_loop(Q0, Dst, MinCap, D, P) :-
    (   pq_pop(Q0, K, U, Q1)
    ->  nix(U, UI), arr_get(UI, D, DU),
        (   K > DU
        ->  dij_loop(Q1, Dst, MinCap, D, P)          % stale entry
        ;   U == Dst
        ->  true
        ;   findall(V-W, ( edge(U, V, W, C), C >= MinCap ), Ns),
            dij_relax(Ns, U, K, Q1, D, P, Q2),
            dij_loop(Q2, Dst, MinCap, D, P)
        )
    ;   true
    ).

dij_relax([], _, _, Q, _, _, Q).
dij_relax([V-W|Ns], U, K, Q0, D, P, Q) :-
    ND is K + W, nix(V, VI), arr_get(VI, D, DV),
    (   DV \== inf, DV =< ND
    ->  dij_relax(Ns, U, K, Q0, D, P, Q)
    ;   arr_set(VI, D, ND), arr_set(VI, P, U), pq_push(Q0, ND, V, Q1),
        dij_relax(Ns, U, K, Q1, D, P, Q)
    ).

dist_of(D, N, X) :- nix(N, I), arr_get(I, D, X), X \== inf.

% widest(+Src, +Dst, +MinCap, -B): the largest bottleneck capacity of a path Src..Dst.
widest(Src, Dst, MinCap, B) :-
    nix_count(N), arr_new(N, -1, BA), Big = 1.0e300,
    nix(Src, SI), arr_set(SI, BA, Big),
    pq_new(Q0), Neg is -Big, pq_push(Q0, Neg, Src, Q1),
    wid_loop(Q1, Dst, MinCap, BA, B).

wid_loop(Q0, Dst, MinCap, BA, B) :-
    pq_pop(Q0, NK, U, Q1),
    K is -NK, nix(U, UI), arr_get(UI, BA, BU),
    (   K < BU
    ->  wid_loop(Q1, Dst, MinCap, BA, B)
    ;   U == Dst
    ->  B = K
    ;   findall(V-C, ( edge(U, V, _, C), C >= MinCap ), Ns),
        wid_relax(Ns, K, Q1, BA, Q2),
        wid_loop(Q2, Dst, MinCap, BA, B)
    ).

wid_relax([], _, Q, _, Q).
wid_relax([V-C|Ns], K, Q0, BA, Q) :-
    NB is min(K, C), nix(V, VI), arr_get(VI, BA, BV),
    (   BV >= NB
    ->  wid_relax(Ns, K, Q0, BA, Q)
    ;   arr_set(VI, BA, NB), Neg is -NB, pq_push(Q0, Neg, V, Q1),
        wid_relax(Ns, K, Q1, BA, Q)
    ).

% path_back(+Pred, +Src, +Dst, -Path): Src .. Dst following predecessors.
path_back(Pred, Src, Dst, Path) :- path_back(Pred, Src, Dst, [], Path).
path_back(_, Src, Src, Acc, [Src|Acc]) :- !.
path_back(Pred, Src, N, Acc, Path) :-
    nix(N, I), arr_get(I, Pred, P), P \== none, path_back(Pred, Src, P, [N|Acc], Path).

% shortest_path(+Src, +Dst, +Criterion, -Path, -Length, -Bottleneck) or throws plan_failure(E).
% distance: fewest metres; capacity: the widest path (largest narrowest passage), and among the
% widest ones the shortest.
shortest_path(Src, Dst, Crit, Path, Len, Bottleneck) :-
    must_be_node(Src), must_be_node(Dst),
    par(min_capacity, M),
    (   Src =:= Dst
    ->  Path = [Src], Len = 0, Bottleneck = inf
    ;   Crit == distance
    ->  dijkstra(Src, Dst, M, D, P),
        ( dist_of(D, Dst, Len) -> true ; throw(plan_failure(no_path(Src, Dst))) ),
        path_back(P, Src, Dst, Path), path_bottleneck(Path, Bottleneck)
    ;   Crit == capacity
    ->  ( widest(Src, Dst, M, B) -> true ; throw(plan_failure(no_path(Src, Dst))) ),
        MinCap is max(M, B),
        dijkstra(Src, Dst, MinCap, D, P), dist_of(D, Dst, Len),
        path_back(P, Src, Dst, Path), Bottleneck = B
    ;   throw(plan_failure(bad_criterion(Crit)))
    ).

must_be_node(N) :-
    ( node(N, _, _, _, _, _, _, _) -> true ; throw(plan_failure(unknown_node(N))) ).

reachable(A, B) :- par(min_capacity, M), dijkstra(A, B, M, D, _), dist_of(D, B, _).

path_bottleneck([_], inf) :- !.
path_bottleneck([A, B|Ns], C) :-
    edge_between(A, B, _, C0), path_bottleneck([B|Ns], C1),
    ( C1 == inf -> C = C0 ; C is min(C0, C1) ).

% edge_between(A, B, D, C): the edge used between two consecutive path nodes (shortest when
% the graph holds several, narrower than min_capacity excluded).
edge_between(A, B, D, C) :-
    par(min_capacity, M),
    findall(D0-C0, ( edge(A, B, D0, C0), C0 >= M ), Es), msort(Es, [D-C|_]).

% ---- visiting a set of nodes: greedy nearest neighbour, then 2-opt ----
% The targets are visited in an open tour starting at Start over graph shortest-path distances.
% Nearest neighbour gives a tour typically within 25 % of the optimum; 2-opt segment reversals
% (first improvement, until a round improves nothing or two_opt_rounds rounds) remove its
% crossings, typically to within 5 %. Both are O(k^2) per round for k targets.

% tour(+Start, +Targets, -Order, -Length, -Unreachable, -Preds): Order lists the reachable
% targets; Preds maps each tour node (and Start) to its predecessor map for expanding legs.
tour(Start, Targets0, Order, Length, Unreachable, Preds) :-
    par(min_capacity, M),
    dijkstra(Start, none, M, D0, P0),
    exclude(==(Start), Targets0, Targets1),
    partition(reached(D0), Targets1, Targets, Unreachable),
    Nodes = [Start|Targets], length(Nodes, K),
    findall(N-(D-P), ( member(N, Targets), dijkstra(N, none, M, D, P) ), DPs),
    Pairs = [Start-(D0-P0)|DPs],
    arr_from_list(Nodes, NodeArr),
    findall(Row, ( member(_-(D-_), Pairs), dist_row(Nodes, D, Row) ), Rows),
    arr_from_list(Rows, Mat),
    nearest_neighbour(K, Mat, Idx0),
    par(two_opt_rounds, R),
    two_opt(R, Mat, Idx0, Idx),
    tour_cost(Idx, Mat, Length),
    findall(N, ( member(I, Idx), arr_get(I, NodeArr, N) ), [_|Order]),
    findall(N-P, member(N-(_-P), Pairs), PredPairs),
    map_new(Preds0), foldl(put_pair, PredPairs, Preds0, Preds).

reached(D, N) :- dist_of(D, N, _).

dist_row(Nodes, D, Row) :-
    findall(X, ( member(N, Nodes), dist_of(D, N, X) ), L), arr_from_list(L, Row).

dm(Mat, I, J, D) :- arr_get(I, Mat, R), arr_get(J, R, D).

% nearest_neighbour(+K, +Mat, -Idx): indices 1..K (1 = start), each next the nearest unvisited.
nearest_neighbour(K, Mat, [1|Rest]) :-
    ( K < 2 -> Todo = [] ; numlist(2, K, Todo) ),
    nn_from(1, Todo, Mat, Rest).

nn_from(_, [], _, []) :- !.
nn_from(I, Todo, Mat, [J|Rest]) :-
    findall(D-T, ( member(T, Todo), dm(Mat, I, T, D) ), Ps), keysort(Ps, [_-J|_]),
    exclude(==(J), Todo, Todo1),
    nn_from(J, Todo1, Mat, Rest).

% two_opt(+Rounds, +Mat, +Idx0, -Idx): reverse segments T[i..j] (1 =< i < j, position 0 fixed)
% while that shortens the open tour.
two_opt(Rounds, Mat, Idx0, Idx) :-
    arr_from_list(Idx0, T), length(Idx0, K),
    two_opt_rounds(Rounds, K, Mat, T),
    arr_to_list(T, Idx).

two_opt_rounds(0, _, _, _) :- !.
two_opt_rounds(R, K, Mat, T) :-
    Last is K - 1,
    two_opt_i(1, Last, K, Mat, T, false, Improved),
    (   Improved == true -> R1 is R - 1, two_opt_rounds(R1, K, Mat, T) ; true ).

% Positions are 0-based (array index = position + 1).
two_opt_i(I, Last, _, _, _, C, C) :- I >= Last, !.
two_opt_i(I, Last, K, Mat, T, C0, C) :-
    I1 is I + 1,
    two_opt_j(I, I1, Last, Mat, T, C0, C1),
    two_opt_i(I1, Last, K, Mat, T, C1, C).

two_opt_j(_, J, Last, _, _, C, C) :- J > Last, !.
two_opt_j(I, J, Last, Mat, T, C0, C) :-
    tpos(T, I - 1, A), tpos(T, I, B), tpos(T, J, X),
    dm(Mat, A, B, DAB), dm(Mat, A, X, DAX),
    (   J < Last
    ->  tpos(T, J + 1, Y), dm(Mat, X, Y, DXY), dm(Mat, B, Y, DBY),
        Delta is DAX + DBY - DAB - DXY
    ;   Delta is DAX - DAB
    ),
    (   Delta < -1.0e-9
    ->  reverse_span(T, I, J), C1 = true
    ;   C1 = C0
    ),
    J1 is J + 1,
    two_opt_j(I, J1, Last, Mat, T, C1, C).

tpos(T, PosExpr, V) :- I is PosExpr + 1, arr_get(I, T, V).

reverse_span(T, I, J) :-
    (   I < J
    ->  tpos(T, I, A), tpos(T, J, B), IA is I + 1, JA is J + 1,
        arr_set(IA, T, B), arr_set(JA, T, A),
        I1 is I + 1, J1 is J - 1, reverse_span(T, I1, J1)
    ;   true
    ).

tour_cost([_], _, 0) :- !.
tour_cost([A, B|Is], Mat, C) :- dm(Mat, A, B, D), tour_cost([B|Is], Mat, C1), C is C1 + D.
