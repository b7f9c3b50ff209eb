% planner.pl: loads the planner (the TFSC model, the temporal network, the knowledge base, the task
% library and the bridge API). Engine-specific code is in engine_swi.pl only.
:- ensure_loaded(engine_swi).
:- ensure_loaded(knowledge).
:- ensure_loaded(tfsc).
:- ensure_loaded(stn).
:- ensure_loaded(graph).
:- ensure_loaded(tasks).
:- ensure_loaded(api).
