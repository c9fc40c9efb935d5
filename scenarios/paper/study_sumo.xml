<?xml version="1.0" encoding="UTF-8"?>
<!-- A small SUMO study: attack strength x ACC penetration x attacked share x SUMO seed on the
     paper's string (study_sumo_experiment.xml), 2 x 2 x 2 x 2 = 16 embedded-SUMO runs.
       acc-attack sweep scenarios/paper/study_sumo.xml (option) out out/study_sumo (option) jobs 2
       mpirun -np 2 acc-attack sweep scenarios/paper/study_sumo.xml (option) out out/study_sumo_mpi -->
<study experiment="study_sumo_experiment.xml">
    <parameter name="r1" values="-0.9 -0.5"/>
    <penetration values="0.3 0.6"/>
    <attackedShare values="0.5 1"/>
    <seeds values="1 2"/>
    <engine name="sumo"/>
</study>
