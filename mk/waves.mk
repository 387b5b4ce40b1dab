# The wave model (dynamics/waves.*) must give the same bits in every process and on every
# machine: no floating-point contraction into FMA even where -march allows it (GCC's C++
# default is -ffp-contract=fast). -fno-fast-math is already global.
$(OBJ)/dynamics/waves.cpp.o: CXXFLAGS += -ffp-contract=off
