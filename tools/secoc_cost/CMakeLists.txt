# secoc_cost: SecOC sign / verify cost per frame (host clock; callgrind instructions).
gw_executable(secoc_cost SOURCES secoc_cost.cpp DEPS gw_secoc)
