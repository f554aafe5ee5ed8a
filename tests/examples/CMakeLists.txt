# Solver-workflow tests: the example adaptation loops (C++ and Python) through a real server.
