"""The plant a scenario runs against: port maps (:mod:`cosim.plant.portmap`) and the checked
setup of the FMU, its map and its parameters (:mod:`cosim.plant.setup`)."""
