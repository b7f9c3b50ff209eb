% run_tests.pl: the plunit suite of the planner.  swipl -q eclipse/tests/run_tests.pl
% Exit status 0 when every test passes, 1 otherwise.
:- initialization(main, main).
:- prolog_load_context(directory, D), atom_concat(D, '/../planner', P), ensure_loaded(P).
:- use_module(library(plunit)).
:- prolog_load_context(directory, D), atom_concat(D, '/fixtures', P), ensure_loaded(P).
:- prolog_load_context(directory, D),
   forall(member(F, [test_tfsc, test_stn, test_knowledge, test_tasks]),
          ( atomic_list_concat([D, '/', F, '.plt'], P), consult(P) )).

main :- ( run_tests -> halt(0) ; halt(1) ).
