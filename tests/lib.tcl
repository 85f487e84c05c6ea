# lib.tcl - helpers for the expect tests.  Each check prints one line,
# "ok - NAME" or "not ok - NAME" with what was observed; tests/run.sh counts
# them.  GS_TMP is a fresh scratch directory per test file.
set testdir [file dirname [file normalize [info script]]]
set gs [file join [file dirname $testdir] gearscope]
# make check-sanitize points the suite at an instrumented build (GS_BIN) that
# runs a few times slower; GS_SLOW scales every expect timeout, the ones a
# test sets itself too (a write trace on ::timeout), by that factor
if {[info exists env(GS_BIN)]} { set gs [file normalize $env(GS_BIN)] }
set gs_slow 1
if {[info exists env(GS_SLOW)]} { set gs_slow $env(GS_SLOW) }
proc gs_scale_timeout {args} {
    if {$::gs_slow != 1 && [string is integer -strict $::timeout] && $::timeout > 0} {
        set ::timeout [expr {int(ceil($::timeout * $::gs_slow))}]
    }
}
trace add variable ::timeout write gs_scale_timeout
set tmp $env(GS_TMP)
set env(INPUTRC) [file join $testdir inputrc]
set env(GEARSCOPE_HISTORY) [file join $tmp history]
set env(LC_ALL) C
set timeout 10
log_user 0
fconfigure stdout -buffering line

proc ok {cond name {detail ""}} {
    if {$cond} {
        puts "ok - $name"
    } else {
        puts "not ok - $name"
        if {$detail ne ""} { puts "#   $detail" }
    }
}

proc check_eq {obs exp name} {
    ok [expr {$obs eq $exp}] $name "observed: [list $obs]\n#   expected: [list $exp]"
}

proc check_match {pattern obs name} {
    ok [string match $pattern $obs] $name "observed: [list $obs]\n#   pattern:  [list $pattern]"
}

# Run gearscope without a terminal; returns {status stdout stderr}.
# stdin comes from `input` (a string), never from the test's terminal.
proc gs_run {input args} {
    set errf [file join $::tmp stderr.txt]
    set outf [file join $::tmp stdout.txt]
    set inf [file join $::tmp stdin.txt]
    set f [open $inf w]
    puts -nonewline $f $input
    close $f
    set status 0
    if {[catch {exec $::gs {*}$args < $inf > $outf 2> $errf} msg opts]} {
        set code [dict get $opts -errorcode]
        if {[lindex $code 0] eq "CHILDSTATUS"} {
            set status [lindex $code 2]
        } else {
            set status "error: $msg"
        }
    }
    set out [string trimright [read_file $outf] "\n"]
    set err [read_file $errf]
    return [list $status $out [string trimright $err "\n"]]
}

# Run -c CMDS and check status, stdout and stderr exactly.
proc check_c {cmds status out err name} {
    lassign [gs_run "" -c $cmds] s o e
    check_eq [list $s $o $e] [list $status $out $err] $name
}

proc write_file {path text} {
    set f [open $path w]
    puts -nonewline $f $text
    close $f
}

proc read_file {path} {
    set f [open $path r]
    set t [read $f]
    close $f
    return $t
}

# Start gearscope on a pty; the prompt must appear.
proc gs_spawn {args} {
    global spawn_id spawn_out
    spawn -noecho $::gs {*}$args
    # a wide terminal, so that readline never wraps a long echoed line
    catch {stty columns 1000 rows 50 < $spawn_out(slave,name)}
    expect {
        "gearscope> " { return 1 }
        timeout { return 0 }
        eof { return 0 }
    }
}

# Type a line and wait for the next prompt; returns what came between.
proc gs_say {line} {
    global spawn_id
    send -- "$line\r"
    # the echo first, so that an earlier prompt cannot end the wait
    expect {
        -ex "$line\r\n" {}
        timeout { return "<timeout>" }
        eof { return "<eof>" }
    }
    expect {
        -re "(.*)gearscope> $" {
            # (expect's gate-keeper fills 1,string with the prompt itself
            # when nothing came before it: a command that printed nothing)
            if {$expect_out(0,string) eq "gearscope> "} { return "$line\n" }
            return "$line\n[string map {"\r" ""} $expect_out(1,string)]"
        }
        timeout { return "<timeout>" }
        eof { return "<eof>" }
    }
}

# Ctrl-C at the prompt, and wait for the fresh prompt on its own line.
proc interrupt {} {
    global spawn_id
    send -- "\003"
    expect {
        -ex "\r\ngearscope> " { return 1 }
        timeout { return 0 }
    }
}

# Ctrl-D, and wait for the end; a session that does not leave is killed, so
# that a failure cannot hang the run.
proc gs_close {} {
    global spawn_id
    send -- "\004"
    expect {
        eof { wait; return 1 }
        timeout {
            ok 0 "Ctrl-D ends the session"
            catch {exec kill -9 [exp_pid]}
            catch {wait}
            return 0
        }
    }
}
