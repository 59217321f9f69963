MODULE deburr_naive
    ! Deburr two castings; the move between them is deliberately naive.
    PERS tooldata spindle:=[TRUE,[[0,0,220],[1,0,0,0]],[6.5,[0,0,80],[1,0,0,0],0,0,0]];
    TASK PERS wobjdata stand_left:=[FALSE,TRUE,"",[[800,900,700],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];
    TASK PERS wobjdata stand_right:=[FALSE,TRUE,"",[[800,-900,700],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];
    CONST jointtarget home:=[[-90,-60,20,0,90,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget left_above:=[[0,0,250],[0,0,1,0],[-1,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget left_edge:=[[120,0,100],[0,0,1,0],[-1,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget left_aux:=[[0,120,100],[0,0,1,0],[-1,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget left_edge2:=[[-120,0,100],[0,0,1,0],[-1,0,0,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget right_above:=[[0,0,250],[0,0,1,0],[-2,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget right_edge:=[[120,0,100],[0,0,1,0],[-2,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget right_aux:=[[0,120,100],[0,0,1,0],[-2,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget right_edge2:=[[-120,0,100],[0,0,1,0],[-2,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];

    PROC main()
        ConfJ \On;
        ConfL \On;
        MoveAbsJ home, v5000, fine, spindle;
        MoveJ left_above, v4000, fine, spindle \WObj:=stand_left;
        MoveL left_edge, v200, fine, spindle \WObj:=stand_left;
        SetDO spindle_on, 1;
        MoveC left_aux, left_edge2, v50, fine, spindle \WObj:=stand_left;
        SetDO spindle_on, 0;
        MoveL left_above, v200, fine, spindle \WObj:=stand_left;
        ! NAIVE MOVE: this LIN goes straight from the left casting to the right one and cuts through the pillar (x = 900 mm, y = 0). The collision check must report it; the fix is a PTP via a point in front of the pillar (x < 500 mm), see deburr_safe.
        MoveL right_above, v500, fine, spindle \WObj:=stand_right;
        MoveL right_edge, v200, fine, spindle \WObj:=stand_right;
        SetDO spindle_on, 1;
        MoveC right_aux, right_edge2, v50, fine, spindle \WObj:=stand_right;
        SetDO spindle_on, 0;
        MoveL right_above, v200, fine, spindle \WObj:=stand_right;
        MoveAbsJ home, v5000, fine, spindle;
    ENDPROC
ENDMODULE
