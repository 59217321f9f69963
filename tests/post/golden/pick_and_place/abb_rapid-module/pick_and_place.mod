MODULE pick_and_place
    ! Move three boxes from the conveyor to the pallet.
    PERS tooldata vacuum:=[TRUE,[[0,0,105],[1,0,0,0]],[0.45,[0,0,35],[1,0,0,0],0,0,0]];
    TASK PERS wobjdata conveyor:=[FALSE,TRUE,"",[[350,340,450],[0,0,0,1]],[[0,0,0],[1,0,0,0]]];
    TASK PERS wobjdata pallet:=[FALSE,TRUE,"",[[300,-320,485],[1,0,0,0]],[[0,0,0],[1,0,0,0]]];
    CONST jointtarget home:=[[0,0,0,0,30,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pick1_above:=[[290,0,120],[0,0,1,0],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pick1:=[[290,0,40],[0,0,1,0],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget place1_above:=[[-90,0,120],[0,0,1,0],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget place1:=[[-90,0,40],[0,0,1,0],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pick2_above:=[[220,0,120],[0,0,1,0],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pick2:=[[220,0,40],[0,0,1,0],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget place2_above:=[[0,0,120],[0,0,1,0],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget place2:=[[0,0,40],[0,0,1,0],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pick3_above:=[[150,0,120],[0,0,1,0],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget pick3:=[[150,0,40],[0,0,1,0],[0,0,-2,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget place3_above:=[[90,0,120],[0,0,1,0],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];
    CONST robtarget place3:=[[90,0,40],[0,0,1,0],[-1,0,-1,0],[9E+09,9E+09,9E+09,9E+09,9E+09,9E+09]];

    PROC main()
        ConfJ \On;
        ConfL \On;
        MoveAbsJ home, v5000, fine, vacuum;
        ! box 1
        MoveJ pick1_above, v4000, fine, vacuum \WObj:=conveyor;
        WaitDI part_present, 1 \MaxTime:=10;
        MoveL pick1, v200, fine, vacuum \WObj:=conveyor;
        SetDO vacuum_on, 1;
        WaitDI vacuum_ok, 1 \MaxTime:=1;
        ! GRIPPER CLOSE tool=vacuum part=box_1 (simulation only)
        MoveL pick1_above, v400, z20, vacuum \WObj:=conveyor;
        MoveJ place1_above, v4000, z30, vacuum \WObj:=pallet;
        MoveL place1, v200, fine, vacuum \WObj:=pallet;
        SetDO vacuum_on, 0;
        ! GRIPPER OPEN tool=vacuum part=box_1 (simulation only)
        SetDO blow_off, 1;
        WaitTime 0.1;
        SetDO blow_off, 0;
        MoveL place1_above, v400, z20, vacuum \WObj:=pallet;
        ! box 2
        MoveJ pick2_above, v4000, fine, vacuum \WObj:=conveyor;
        WaitDI part_present, 1 \MaxTime:=10;
        MoveL pick2, v200, fine, vacuum \WObj:=conveyor;
        SetDO vacuum_on, 1;
        WaitDI vacuum_ok, 1 \MaxTime:=1;
        ! GRIPPER CLOSE tool=vacuum part=box_2 (simulation only)
        MoveL pick2_above, v400, z20, vacuum \WObj:=conveyor;
        MoveJ place2_above, v4000, z30, vacuum \WObj:=pallet;
        MoveL place2, v200, fine, vacuum \WObj:=pallet;
        SetDO vacuum_on, 0;
        ! GRIPPER OPEN tool=vacuum part=box_2 (simulation only)
        SetDO blow_off, 1;
        WaitTime 0.1;
        SetDO blow_off, 0;
        MoveL place2_above, v400, z20, vacuum \WObj:=pallet;
        ! box 3
        MoveJ pick3_above, v4000, fine, vacuum \WObj:=conveyor;
        WaitDI part_present, 1 \MaxTime:=10;
        MoveL pick3, v200, fine, vacuum \WObj:=conveyor;
        SetDO vacuum_on, 1;
        WaitDI vacuum_ok, 1 \MaxTime:=1;
        ! GRIPPER CLOSE tool=vacuum part=box_3 (simulation only)
        MoveL pick3_above, v400, z20, vacuum \WObj:=conveyor;
        MoveJ place3_above, v4000, z30, vacuum \WObj:=pallet;
        MoveL place3, v200, fine, vacuum \WObj:=pallet;
        SetDO vacuum_on, 0;
        ! GRIPPER OPEN tool=vacuum part=box_3 (simulation only)
        SetDO blow_off, 1;
        WaitTime 0.1;
        SetDO blow_off, 0;
        MoveL place3_above, v400, z20, vacuum \WObj:=pallet;
        MoveAbsJ home, v5000, fine, vacuum;
    ENDPROC
ENDMODULE
