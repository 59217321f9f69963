"""Default RAPID templates. Replace any by name (ExportOptions.templates or [templates] in an
options file); fields are @name or @{name}, @@ is a literal @. Lines are indented by the writer
(4 spaces in the module, 8 in a procedure).

  module_header (@name), module_footer (@name)   lines after MODULE / before ENDMODULE
  description (@text)                            one comment line per line of the description
  main_start (@conf), main_end ()                first / last lines of the entry procedure
  movej, movel (@target @speed @zone @tool @wobj), movec (@via @target @speed @zone @tool @wobj),
  moveabsj (@target @speed @zone @tool)
  set_output (@signal @value), wait (@seconds), wait_input (@signal @value),
  wait_input_timeout (@signal @value @seconds)
  accset (@acc), pathacclim_on (@acc), pathacclim_off ()
  spline_begin (@count), spline_end (), comment (@text), gripper (@action @tool @part), call (@name)
"""

TEMPLATES = {
    "module_header": "",
    "module_footer": "",
    "description": "! @text",
    "main_start": "ConfJ \\@conf;\nConfL \\@conf;",
    "main_end": "",
    "movej": "MoveJ @target, @speed, @zone, @tool \\WObj:=@wobj;",
    "movel": "MoveL @target, @speed, @zone, @tool \\WObj:=@wobj;",
    "movec": "MoveC @via, @target, @speed, @zone, @tool \\WObj:=@wobj;",
    "moveabsj": "MoveAbsJ @target, @speed, @zone, @tool;",
    "set_output": "SetDO @signal, @value;",
    "wait": "WaitTime @seconds;",
    "wait_input": "WaitDI @signal, @value;",
    "wait_input_timeout": "WaitDI @signal, @value \\MaxTime:=@seconds;",
    "accset": "AccSet @acc, 100;",
    "pathacclim_on": "PathAccLim TRUE \\AccMax:=@acc, TRUE \\DecelMax:=@acc;",
    "pathacclim_off": "PathAccLim FALSE, FALSE;",
    "spline_begin": "! olp spline begin: @count points as MoveC/MoveL",
    "spline_end": "! olp spline end",
    "comment": "! @text",
    "gripper": "! GRIPPER @action tool=@tool@part (simulation only)",
    "call": "@name;",
}
