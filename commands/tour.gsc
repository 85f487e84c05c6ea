# tour.gsc - a first look at the workbench: the paper session's parameters,
# units, refusals and session files.  Run it with: gearscope commands/tour.gsc
show fault operation
# values take units; a bare number is in the display unit
set ecc 50um speed 20.7Hz
show ecc speed
# a value outside its range, or of the wrong kind, is refused with what is
# allowed, and nothing of that command is applied (onerror continue lets
# the tour go on past the refusals; a script stops at its first by default)
set onerror continue
set ecc -3um
set speed 3mm
show ecc
set onerror stop
# a session file: one set line per parameter, written atomically; load
# reads it back whole or not at all
save plots/tour.gss
reset
load plots/tour.gss
show ecc
status
