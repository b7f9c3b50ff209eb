% stn.pl: simple temporal networks. Time points are 0..N-1, point 0 being the origin (plan start).
% A constraint is e(U, V, W): t(V) - t(U) =< W, an edge U -> V of weight W in the distance graph.
% Constraints come in named groups; the network is consistent iff the distance graph has no
% negative cycle (Bellman-Ford). Earliest time of X = -dist(X -> 0), latest = dist(0 -> X).

% stn_solve(+N, +Groups, -Result): Groups = [g(Name, Edges), ...] in order of priority.
% Result = bounds(Earliest, Latest) (arrays of N numbers; inf when unbounded above), or
% inconsistent(Name): Name is the first group that, added to those before it, has no solution.
stn_solve(N, Groups, Result) :-
    groups_edges(Groups, Es),
    (   no_negative_cycle(N, Es)
    ->  earliest(N, Es, Est), latest(N, Es, Lst), Result = bounds(Est, Lst)
    ;   length(Groups, K), culprit(N, Groups, 1, K, I), nth1(I, Groups, g(Name, _)),
        Result = inconsistent(Name)
    ).

groups_edges(Groups, Es) :- findall(E, ( member(g(_, Gs), Groups), member(E, Gs) ), Es).

stn_consistent(N, Groups) :- groups_edges(Groups, Es), no_negative_cycle(N, Es).

% no_negative_cycle(+N, +Edges): Bellman-Ford from a virtual source joined to every point by a
% 0-weight edge (all distances start at 0); a negative cycle keeps lowering them after N rounds.
no_negative_cycle(N, Es) :-
    N1 is N + 1, arr_new(N, 0, D), bf_rounds(N1, back, Es, D).

% culprit(+N, +Groups, +Lo, +Hi, -I): the smallest I in Lo..Hi whose prefix Groups[1..I] is
% inconsistent (the full list is); binary search.
culprit(_, _, I, I, I) :- !.
culprit(N, Groups, Lo, Hi, I) :-
    Mid is (Lo + Hi) // 2,
    length(Prefix, Mid), append(Prefix, _, Groups),
    (   stn_consistent(N, Prefix) -> Lo1 is Mid + 1, culprit(N, Groups, Lo1, Hi, I)
    ;   culprit(N, Groups, Lo, Mid, I)
    ).

% earliest(+N, +Edges, -Est): for a network without negative cycles, the shortest distances to the
% origin, D(U) = min(W + D(V)); Est(X) = -D(X) (0 when X has no path to 0, i.e. is not bounded
% from below: plans bound every point by the origin).
earliest(N, Es, Est) :-
    arr_new(N, inf, D), arr_set(1, D, 0),
    bf_rounds(N, back, Es, D),
    arr_to_list(D, Ds), maplist(negate_dist, Ds, L), arr_from_list(L, Est).

negate_dist(inf, 0) :- !.
negate_dist(D, E) :- E is -D.

% latest(+N, +Edges, -Lst): shortest distances from the origin; inf where unbounded.
latest(N, Es, Lst) :-
    arr_new(N, inf, L), arr_set(1, L, 0),
    bf_rounds(N, fwd, Es, L), Lst = L.

% bf_rounds(+N, +Dir, +Edges, !D): relax until nothing changes; fails if round N still changes.
bf_rounds(N, Dir, Es, D) :- bf_rounds(0, N, Dir, Es, D).
bf_rounds(R, N, Dir, Es, D) :-
    relax_all(Es, Dir, D, false, Changed),
    (   Changed == false -> true
    ;   R1 is R + 1, R1 < N, bf_rounds(R1, N, Dir, Es, D)
    ).

relax_all([], _, _, C, C).
relax_all([e(U, V, W)|Es], Dir, D, C0, C) :-
    (   Dir == back -> From = V, To = U ; From = U, To = V ),
    I is From + 1, arr_get(I, D, DF),
    (   DF \== inf,
        Cand is DF + W, J is To + 1, arr_get(J, D, DT),
        ( DT == inf -> true ; Cand < DT - 1.0e-9 )
    ->  arr_set(J, D, Cand), relax_all(Es, Dir, D, true, C)
    ;   relax_all(Es, Dir, D, C0, C)
    ).

% stn_minimal(+N, +Edges, -M): all-pairs shortest distances (Floyd-Warshall), M = array of N rows
% of N values (inf when no path); fails on a negative cycle. For small networks and for checking.
stn_minimal(N, Es, M) :-
    numlist(1, N, Is),
    findall(Row, ( member(I, Is), arr_new(N, inf, Row0), arr_set(I, Row0, 0), Row = Row0 ), Rows),
    arr_from_list(Rows, M),
    fw_init(Es, M),
    fw_k(Is, Is, M),
    \+ ( member(I, Is), arr_get(I, M, R), arr_get(I, R, Dii), Dii < -1.0e-9 ).

fw_init([], _).
fw_init([e(U, V, W)|Es], M) :-
    I is U + 1, J is V + 1, arr_get(I, M, R),
    fw_lower(J, R, W), fw_init(Es, M).

fw_lower(J, R, W) :- arr_get(J, R, Old), ( Old == inf ; W < Old - 1.0e-12 ), !, arr_set(J, R, W).
fw_lower(_, _, _).

fw_k([], _, _).
fw_k([K|Ks], Is, M) :- arr_get(K, M, RK), fw_i(Is, K, RK, Is, M), fw_k(Ks, Is, M).

fw_i([], _, _, _, _).
fw_i([I|Rest], K, RK, Is, M) :-
    arr_get(I, M, RI), arr_get(K, RI, DIK),
    ( DIK == inf -> true ; fw_j(Is, DIK, RK, RI) ),
    fw_i(Rest, K, RK, Is, M).

fw_j([], _, _, _).
fw_j([J|Js], DIK, RK, RI) :-
    arr_get(J, RK, DKJ),
    ( DKJ == inf -> true ; S is DIK + DKJ, fw_lower(J, RI, S) ),
    fw_j(Js, DIK, RK, RI).

% ---- Allen relations between activities, compiled to edges ----
% An activity is a pair of points i(S, E) (start, end). Relations are taken non-strictly (a
% network has no strict inequalities): before(A, B) allows B to start right when A ends.

le(X, Y, e(Y, X, 0)).          % t(X) =< t(Y)

allen(before(A, B), [E]) :- A = i(_, EA), B = i(SB, _), le(EA, SB, E).
allen(after(A, B), Es) :- allen(before(B, A), Es).
allen(meets(A, B), [E1, E2]) :- A = i(_, EA), B = i(SB, _), le(EA, SB, E1), le(SB, EA, E2).
allen(met_by(A, B), Es) :- allen(meets(B, A), Es).
allen(overlaps(A, B), [E1, E2, E3]) :-
    A = i(SA, EA), B = i(SB, EB), le(SA, SB, E1), le(SB, EA, E2), le(EA, EB, E3).
allen(overlapped_by(A, B), Es) :- allen(overlaps(B, A), Es).
allen(during(A, B), [E1, E2]) :- A = i(SA, EA), B = i(SB, EB), le(SB, SA, E1), le(EA, EB, E2).
allen(contains(A, B), Es) :- allen(during(B, A), Es).
allen(starts(A, B), [E1, E2, E3]) :-
    A = i(SA, EA), B = i(SB, EB), le(SA, SB, E1), le(SB, SA, E2), le(EA, EB, E3).
allen(started_by(A, B), Es) :- allen(starts(B, A), Es).
allen(finishes(A, B), [E1, E2, E3]) :-
    A = i(SA, EA), B = i(SB, EB), le(EA, EB, E1), le(EB, EA, E2), le(SB, SA, E3).
allen(finished_by(A, B), Es) :- allen(finishes(B, A), Es).
allen(equals(A, B), [E1, E2, E3, E4]) :-
    A = i(SA, EA), B = i(SB, EB), le(SA, SB, E1), le(SB, SA, E2), le(EA, EB, E3), le(EB, EA, E4).

allen_relation(R) :-
    memberchk(R, [before, after, meets, met_by, overlaps, overlapped_by, during, contains,
                  starts, started_by, finishes, finished_by, equals]).

% Metric constraints: durations and distances from the origin (point 0).
duration_edges(i(S, E), Lo, Hi, Es) :-
    Neg is -Lo, E1 = e(E, S, Neg),
    ( Hi == inf -> Es = [E1] ; Es = [E1, e(S, E, Hi)] ).
not_before(P, T, e(P, 0, W)) :- W is -T.      % t(P) >= T
not_after(P, T, e(0, P, T)).                  % t(P) =< T
