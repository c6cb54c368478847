# The robot model of thesis Fig. 50 (§4.3): skills come from inheriting skill
# concepts; MobiPick is an assembly of a MiR 200 and a UR arm and gets the
# skills of both. (In the MRK4.0 scenario, Table 4 gives the UR arm no screw
# skill and the MobiPick an extra store skill, see kb/mrk40.)
MiR_200:
  parents: [Robot, MoveSkill]
  skills: {move: all}
UR_Arm:
  parents: [Robot, GrabSkill, ScrewSkill]
MobiPick:
  parents: [MiR_200, UR_Arm]
  skills: {grab: all, screw: all}
