"""Default KRL templates. Replace any of them by name (ExportOptions.templates or [templates] in
an options file); fields are written @name or @{name}, @@ is a literal @.

Headers and footers:
  src_header, dat_header   (@name)                   lines before DEF / DEFDAT
  ini                      ()                        the INI fold of the main program
  src_footer, dat_footer   (@name)                   lines before END / ENDDAT
  description              (@text)                   one line per line of the program description
Inline forms (style "inline"):
  ptp_inline   (@point @cont @vel @pdat @tool @base @version @apo @approx)
  lin_inline   (@point @cont @vel @cpdat @tool @base @version @apo @approx)
  circ_inline  (@aux @point @ca @cont @vel @cpdat @tool @base @version @apo @angle @approx)
  set_output_inline (@number @name @value @version), wait_inline (@seconds @version),
  wait_input_inline (@number @name @not @condition @version)
Plain statements (style "plain", and inline-style moves that need a tool or base frame written out):
  ptp_plain (@setup @target @approx), lin_plain (@setup @target @approx),
  circ_plain (@setup @aux @target @angle @approx), set_output_plain (@number @name @value),
  wait_plain (@seconds), wait_input_plain (@number @name @condition)
Both styles:
  spline_block (@setup @points @approx), spline_point (@target), spline_slin (@target @approx)
  wait_input_timeout (@number @name @not @condition @failed @timer @ms @seconds)
  comment (@text), gripper (@action @tool @part), call (@name)
@setup is a block of lines ending in a newline (or empty): the $TOOL, $BASE, $VEL ... assignments
the move needs.
"""

VERSION_FIELDS = "%R @version,%MKUKATPBASIS"

TEMPLATES = {
    "src_header": "&ACCESS RVP\n&REL 1\n&PARAM TEMPLATE = C:\\KRC\\Roboter\\Template\\vorgabe\n&PARAM EDITMASK = *",
    "dat_header": "&ACCESS RVP\n&REL 1\n&PARAM TEMPLATE = C:\\KRC\\Roboter\\Template\\vorgabe\n&PARAM EDITMASK = *",
    "description": "; @text",
    "ini": (
        ";FOLD INI;%{PE}\n"
        "  ;FOLD BASISTECH INI\n"
        "    GLOBAL INTERRUPT DECL 3 WHEN $STOPMESS==TRUE DO IR_STOPM ( )\n"
        "    INTERRUPT ON 3\n"
        "    BAS (#INITMOV,0 )\n"
        "  ;ENDFOLD (BASISTECH INI)\n"
        "  ;FOLD USER INI\n"
        "    ;Make your modifications here\n"
        "\n"
        "  ;ENDFOLD (USER INI)\n"
        ";ENDFOLD (INI)\n"
    ),
    "src_footer": "",
    "dat_footer": "",
    "ptp_inline": (
        ";FOLD PTP @point @{cont}Vel=@vel % @pdat Tool[@tool] Base[@base];%{PE}" + VERSION_FIELDS
        + ",%CMOVE,%VPTP,%P 1:PTP, 2:@point, 3:@apo, 5:@vel, 7:@pdat\n"
        "$BWDSTART=FALSE\n"
        "PDAT_ACT=P@pdat\n"
        "FDAT_ACT=F@point\n"
        "BAS(#PTP_PARAMS,@vel)\n"
        "PTP X@point@approx\n"
        ";ENDFOLD"
    ),
    "lin_inline": (
        ";FOLD LIN @point @{cont}Vel=@vel m/s @cpdat Tool[@tool] Base[@base];%{PE}" + VERSION_FIELDS
        + ",%CMOVE,%VLIN,%P 1:LIN, 2:@point, 3:@apo, 5:@vel, 7:@cpdat\n"
        "$BWDSTART=FALSE\n"
        "LDAT_ACT=L@cpdat\n"
        "FDAT_ACT=F@point\n"
        "BAS(#CP_PARAMS,@vel)\n"
        "LIN X@point@approx\n"
        ";ENDFOLD"
    ),
    "circ_inline": (
        ";FOLD CIRC @aux @point @{ca}@{cont}Vel=@vel m/s @cpdat Tool[@tool] Base[@base];%{PE}" + VERSION_FIELDS
        + ",%CMOVE,%VCIRC,%P 1:CIRC, 2:@aux, 3:@point, 4:@apo, 6:@vel, 8:@cpdat\n"
        "$BWDSTART=FALSE\n"
        "LDAT_ACT=L@cpdat\n"
        "FDAT_ACT=F@point\n"
        "BAS(#CP_PARAMS,@vel)\n"
        "CIRC X@aux, X@point@angle@approx\n"
        ";ENDFOLD"
    ),
    "set_output_inline": (
        ";FOLD OUT @number '@name' State=@value ;%{PE}" + VERSION_FIELDS
        + ",%COUT,%VOUTX,%P 2:@number, 3:@name, 5:@value, 6:\n"
        "$OUT[@number]=@value\n"
        ";ENDFOLD"
    ),
    "wait_inline": (
        ";FOLD WAIT Time=@seconds sec;%{PE}" + VERSION_FIELDS + ",%CWAIT,%VWAIT,%P 2:@seconds\n"
        "WAIT SEC @seconds\n"
        ";ENDFOLD"
    ),
    "wait_input_inline": (
        ";FOLD WAIT FOR @{not}IN @number '@name';%{PE}" + VERSION_FIELDS
        + ",%CEXT_WAIT_FOR,%VEXT_WAIT_FOR,%P 2:@not, 4:, 5:$IN, 6:@number, 7:@name, 9:\n"
        "WAIT FOR ( @condition )\n"
        ";ENDFOLD"
    ),
    "ptp_plain": "@{setup}PTP @target@approx",
    "lin_plain": "@{setup}LIN @target@approx",
    "circ_plain": "@{setup}CIRC @aux, @target@angle@approx",
    "set_output_plain": "$OUT[@number] = @value ; @name",
    "wait_plain": "WAIT SEC @seconds",
    "wait_input_plain": "WAIT FOR @condition ; @name",
    "wait_input_timeout": (
        ";FOLD WAIT FOR @{not}IN @number '@name' max. @seconds s\n"
        "$TIMER[@timer] = 0\n"
        "$TIMER_STOP[@timer] = FALSE\n"
        "WAIT FOR @condition OR ($TIMER[@timer] >= @ms)\n"
        "$TIMER_STOP[@timer] = TRUE\n"
        "IF @failed THEN\n"
        "  HALT ; @name did not come within @seconds s\n"
        "ENDIF\n"
        ";ENDFOLD"
    ),
    "spline_block": "@{setup}SPLINE\n@points\nENDSPLINE@approx",
    "spline_point": "  SPL @target",
    "spline_slin": "SLIN @target@approx",
    "comment": "; @text",
    "gripper": "; GRIPPER @action tool=@tool@part (simulation only)",
    "call": "@name( )",
}
