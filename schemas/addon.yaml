# schemas/addon.yaml: the rules `rtmschema check FOLDER` applies to an addon's configs
# (config.cpp with its includes, model.cfg) read together with its animations. Same rule keys
# as schemas/rtm.yaml (see its header); read with it and bmtr.yaml by rtmschema.schema (codes
# unique across the files). This file has no layout: configs are text in the game's config
# language (rtmschema/config/). Findings are located at a config file, line and column; their
# `path` is the class path of the value (CfgMovesDogs.States.StandIdle.file).
#
# The example language: `tree` maps file paths (relative to the checked folder) to their
# content: a string is a text file; {rtm: EXAMPLE} an animation written from rtm.yaml's
# example language ({} is the default clean one: bones Pelvis, Spine, Spine1); {hex: "..."}
# raw bytes. A fail example's `expect` gives the rule's finding `path` and `at`
# (file:line:column, or file alone for a finding on a file), and in `also` any other finding
# the tree gives. A pass example gives no finding at all, configs and animations alike.

meta:
  id: addon
  title: Addon configs read with their animations (config.cpp, model.cfg, .rtm)
  application: Operation Flashpoint, Arma, Arma 2 (and its mod DayZ), Arma 3 (Bohemia Interactive)
  file-extension: cpp
  license: MIT
doc: |
  An addon is a folder with a config.cpp (a PBO's source); its prefix is the content of its
  $PBOPREFIX$ file, else the folder's name. The configs of the games that play RTM animations
  are read alike: Operation Flashpoint (OFP), Arma, Arma 2 with its mods (DayZ, the Arma 2
  mod; DayZ standalone plays .anm files, not RTM) and Arma 3. They name animations by game
  path (`\prefix\anims\walk.rtm`) in the `file` of CfgMoves*/CfgGestures* states (the
  classes in their `States`, or in OFP's `StatesExt`: CfgMovesMC's, and of the classes
  deriving from it; a class deriving from another plays the states it inherits too, with
  its own skeleton) and in `handAnim[]` of CfgWeapons; a moves or gestures class names the
  skeleton (`skeletonName`) whose bones its animations move, defined in CfgSkeletons of a
  model.cfg, of a config.cpp (as the game's own animation configs and DayZ's define theirs),
  or by the game (Arma 3's CfgMovesMaleSdr and CfgGesturesMale, and its animals', as
  `rtmschema/data/game_skeletons.yaml` lists them).

rules:
  # --- 7xx: configs, skeletons and animations together ------------------------------------
  - code: RTM701
    slug: animation-missing
    severity: error
    summary: A config names an animation file that is not in the addon.
    path: "*"
    doc: >-
      A state's `file` (or a `handAnim[]` entry) names a game path into a checked addon, and
      the addon holds no such file; the message quotes the reference as the config writes it
      (a `file` without `.rtm` means the `.rtm`). The game logs "Cannot open object" or
      "Animation ... not found" and the unit freezes in its previous pose. Usually a file
      renamed or moved after the config was written, or a typing error: fix the path, or add
      the file. A `file` that other states inherit (a base state's, for its variants) is one
      finding, at the value, naming those states too (so are RTM702, RTM708 and RTM709).
    examples:
      pass:
        tree: &tree
          A/config.cpp: &config |
            class CfgPatches { class A { units[] = {}; }; };
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States
                {
                    class Walk
                    {
                        file = "\A\anims\walk.rtm";
                        looped = 0;
                    };
                };
            };
          A/model.cfg: &modelcfg |
            class CfgSkeletons
            {
                class A_Skeleton
                {
                    skeletonInherit = "";
                    skeletonBones[] = {"Pelvis", "", "Spine", "Pelvis", "Spine1", "Spine"};
                };
            };
          A/anims/walk.rtm: {rtm: {}}
      fail:
        tree:
          <<: *tree
          A/anims/walk.rtm: {rtm: {}}
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States
                {
                    class Walk { file = "\A\anims\walk.rtm"; looped = 0; };
                    class Run { file = "\A\anims\run"; looped = 0; };
                };
            };
        expect: {path: CfgMovesA.States.Run.file, at: "A/config.cpp:8:28"}
  - code: RTM702
    slug: animation-path-case
    severity: warning
    summary: An animation path that matches a file only ignoring letter case.
    path: "*"
    doc: >-
      The game's file system ignores case, so the animation plays; packing on a
      case-sensitive file system (Linux, CI) does not find the file, and tools that compare
      paths exactly treat it as missing. The message quotes the reference and the file's real
      name. Write the path as the file is named.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States { class Walk { file = "\a\Anims\Walk.rtm"; looped = 0; }; };
            };
        expect: {path: CfgMovesA.States.Walk.file, at: "A/config.cpp:5:40"}
  - code: RTM703
    slug: skeleton-unknown
    severity: error
    summary: A skeleton name that no model.cfg or config under the tree nor the game defines.
    path: "*"
    doc: >-
      A `skeletonName` (or a `handAnim[]` skeleton, or a `skeletonInherit`) names a skeleton
      that is neither a CfgSkeletons class of a model.cfg (or of a config.cpp, where the game's
      animation configs and older mods define theirs) under the checked folders nor one
      rtmschema knows as the game's (OFP2_ManSkeleton, and the animals' of
      `rtmschema/data/game_skeletons.yaml`: Dog_F, Goat_F...); the message quotes the name. The
      game cannot map the animation's bones and logs "Skeleton ... not found"; the
      animations it chooses for are checked without a skeleton. Fix the name, or check the
      folder that holds the model.cfg too.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "B_Skeleton";
                class States { class Walk { file = "\A\anims\walk.rtm"; looped = 0; }; };
            };
        expect: {path: CfgMovesA.skeletonName, at: "A/config.cpp:4:20"}
  - code: RTM704
    slug: skeleton-bones-odd
    severity: warning
    summary: A skeletonBones[] with an odd number of names.
    path: "*"
    doc: >-
      `skeletonBones[]` lists bone, parent pairs, so it holds an even number of names. With
      an odd number a parent is missing somewhere and every pair after it is shifted: bones
      get the wrong parents. The message says which names look unparented (from the first
      pair whose parent is neither empty nor a bone of the list). The skeleton is still used,
      read as pairs with the last name a root. Give every bone its parent (`""` for a root).
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/model.cfg: |
            class CfgSkeletons
            {
                class A_Skeleton
                {
                    skeletonBones[] = {"Pelvis", "", "Spine", "Pelvis", "Spine1"};
                };
            };
        expect: {path: CfgSkeletons.A_Skeleton, at: "A/model.cfg:5:27"}
  - code: RTM705
    slug: skeleton-cycle
    severity: error
    summary: A loop through skeletonInherit or through bone parents.
    path: "*"
    doc: >-
      A skeleton inherits from itself through `skeletonInherit`, or a bone is its own
      ancestor through the parents `skeletonBones[]` gives. The game's binariser stops or
      hangs on such a hierarchy. A skeleton whose inheritance loops is not used; a parent
      loop is broken at the bone named (read as a root) and the skeleton is used.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/model.cfg: |
            class CfgSkeletons
            {
                class A_Skeleton
                {
                    skeletonBones[] = {"Pelvis", "Spine1", "Spine", "Pelvis", "Spine1", "Spine"};
                };
            };
        expect: {path: CfgSkeletons.A_Skeleton, at: "A/model.cfg:5:28"}
  - code: RTM706
    slug: skeleton-parent-missing
    severity: warning
    summary: A bone whose parent is not a bone of the skeleton.
    path: "*"
    doc: >-
      A pair of `skeletonBones[]` names a parent that the skeleton does not list as a bone
      (not even ignoring case). The game treats the bone as a root, so it no longer follows
      its intended parent: often a typing error or a parent renamed. The bone is read as a
      root. Name an existing bone (or `""` for a root).
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/model.cfg: |
            class CfgSkeletons
            {
                class A_Skeleton
                {
                    skeletonBones[] = {"Pelvis", "", "Spine", "Pelvis", "Spine1", "Chest"};
                };
            };
        expect: {path: CfgSkeletons.A_Skeleton, at: "A/model.cfg:5:61"}
  - code: RTM707
    slug: animation-unused
    severity: info
    summary: An animation of the addon that no config refers to.
    path: "*"
    doc: >-
      An `.rtm` under an addon root that no state's `file` nor `handAnim[]` names (after
      every reference is resolved, ignoring case). It is packed and shipped but never played:
      a leftover, or the config that should play it names another file (see RTM701). The
      finding's path is the file's game path. Informational: delete the file or refer to it.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/anims/old.rtm: {rtm: {}}
        expect: {path: 'A\anims\old.rtm', at: "A/anims/old.rtm"}
  - code: RTM708
    slug: animation-outside
    severity: info
    summary: A reference outside the checked tree, not checked.
    path: "*"
    doc: >-
      A game path (an animation, an `#include`, or an `#if __has_include(...)`, then taken
      as absent) into a prefix that no addon under the checked folders provides, such as the
      game's own `\A3\...` or another mod's. It cannot be checked here, and it is not
      reported as missing. A statement after an include not read (this one, or a missing
      one: RTM711) that its macros would make readable (`class GVAR(wave)`, `author =
      ECSTRING(common,Team);`, `VERSION_CONFIG;`) is not read either, and said here at the
      macro, not as a syntax error (before that include, it is one). So is a `skeletonInherit` naming a class the model.cfg
      only declares (`class Vehicle;`, defined by another model.cfg), or a skeleton class
      inheriting one (`class MyDog: Dog_F {};`): its bones are not known, and the animations
      of that skeleton are checked without one; and so is a skeleton of the game's whose
      bones rtmschema does not know (`skeletonName = "Dog_F";`, or the game's CfgMovesDog_F
      that a mod adds states to). Informational:
      check the folders together (or keep the other mod's headers in a HEMTT `include/`
      folder) to check it too.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States
                {
                    class Walk { file = "\A\anims\walk.rtm"; looped = 0; };
                    class Stand { file = "\A3\anims_f\data\anim\sdr\stand.rtm"; looped = 0; };
                };
            };
        expect: {path: CfgMovesA.States.Stand.file, at: "A/config.cpp:8:30"}
  - code: RTM709
    slug: loop-seam
    severity: warning
    summary: A looped state whose animation ends far from where it starts.
    path: "*"
    doc: >-
      A state with `looped = 1` plays its animation over and over, jumping from the last
      pose back to the first. When those differ by more than any step between neighbouring
      frames, the loop visibly snaps every cycle. Measured as the largest change of any bone
      (a rotation axis component, or the translation in metres) from the last frame to the
      first, against the largest such change between consecutive frames; reported when the
      seam exceeds `seam_ratio` times that step and `min_seam` in absolute terms. Tolerances
      measured on the 30 corpus files and the 59 animations of the two real addons
      (tools/corpus_loop_seams.py): every cycle (walks, runs, trots, sprints, swims, turns,
      idles) has a seam of at most 0.38 times its largest step, every transition (stand to
      sit, dying, weapon raises) 2 to 13 times; a held pose (a carry, 0.99) moves less than
      `min_seam` (0.027). Make the last frame match the first, or set
      `looped = 0` for an animation that is not a cycle.
    parameters:
      seam_ratio:
        default: 1.0
        doc: >-
          The seam may be at most this many times the largest frame-to-frame change
          (measured: cycles at most 0.38, transitions at least 2.0).
      min_seam:
        default: 0.05
        doc: >-
          Seams below this (axis component, or metres) are never reported: a near-static
          pose with jitter is no snap.
    examples:
      pass:
        tree:
          <<: *tree
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States { class Walk { file = "\A\anims\walk.rtm"; looped = 1; }; };
            };
      fail:
        tree:
          <<: *tree
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States { class Walk { file = "\A\anims\walk.rtm"; looped = 1; }; };
            };
          A/anims/walk.rtm:
            rtm:
              times: [0, 0.3, 0.6, 1]
              transforms:
                - {frame: 1, bone: 0, matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0.1, 0]]}
                - {frame: 2, bone: 0, matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0.2, 0]]}
                - {frame: 3, bone: 0, matrix: [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0.3, 0]]}
        expect: {path: CfgMovesA.States.Walk.file, at: "A/config.cpp:5:40"}
  - code: RTM710
    slug: config-syntax
    severity: error
    summary: A config that cannot be parsed.
    path: "*"
    doc: >-
      The config language or its preprocessor is broken at the line and column given: the
      message says what was expected and what was found (a missing `;`, an unclosed class,
      an empty array element, an unknown `#` directive, a macro used with the wrong number
      of arguments, a file that is binary or UTF-16, not config text). The game's binariser
      refuses the file, or reads something else than was meant. The check goes on after the
      statement; it stops after many errors, at a macro that nests or expands without end,
      or past the size limit of its text: that finding names the included files it did not
      read (they are not counted clean). Fix the syntax at that place (save a UTF-16 file as
      UTF-8). A config file that cannot be read at all (gone, a FIFO or device, no
      permission, over 32 MiB or
      `--max-file-size`) is not this finding: it is an input that cannot be read, as
      an animation that cannot be read is (exit 2).
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/config.cpp: |
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States
                {
                    class Walk
                    {
                        file = "\A\anims\walk.rtm";
                        looped 0;
                    };
                };
            };
        expect: {path: CfgMovesA.States.Walk, at: "A/config.cpp:10:20"}
  - code: RTM711
    slug: include-missing
    severity: error
    summary: An include that names no file, or includes itself.
    path: "*"
    doc: >-
      An `#include` whose file is not there (relative to the including file, or by game path
      into a checked addon), or that includes itself through others (the message shows the
      chain). The binariser stops with "Include file not found"; what the file would define
      is missing. Includes into prefixes outside the checked tree are RTM708, not this.
      Fix the path, or break the loop.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/config.cpp: |
            #include "\A\CfgMoves.hpp"
            class CfgMovesBasic;
            class CfgMovesA: CfgMovesBasic
            {
                skeletonName = "A_Skeleton";
                class States { class Walk { file = "\A\anims\walk.rtm"; looped = 0; }; };
            };
        expect: {path: "#include", at: "A/config.cpp:1:1"}
  - code: RTM712
    slug: config-binarised
    severity: info
    summary: A rapified config.bin, not checked.
    path: "*"
    doc: >-
      A `config.bin` is a binarised (rapified) config, what the packer makes from the
      config.cpp; its format is out of scope here, so it is not read. In a source folder it
      is often a stale leftover that the packer may prefer over the config.cpp. Check the
      config.cpp it was made from.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          A/config.bin: {hex: "00726150000000000800000000"}
        expect: {path: 'A\config.bin', at: "A/config.bin"}
  - code: RTM713
    slug: prefix-shared
    severity: warning
    summary: Two addon roots with one prefix.
    path: "*"
    doc: >-
      Two checked addons have the same prefix (ignoring case): from their `$PBOPREFIX$`
      files, or from their folders' names where they have none, such as a copy of an addon
      beside it (`FCLA - Copy`, whose prefix file still says `FCLA`) or two versions of one
      shipped together. Two PBOs with one prefix conflict in the game: it reads the files of
      one of them (which one is load order), so the other's animations, models and configs'
      files are shadowed. The finding is at the second addon's prefix file (or its config.cpp
      when the prefix is its folder's name) and names both folders. Each version is checked
      as the one the game would load: its states' files and skeletons are its own. Delete
      the copy, give one of them another prefix, or check one of them.
    examples:
      pass:
        tree: *tree
      fail:
        tree:
          <<: *tree
          B/$PBOPREFIX$: "A\n"
          B/config.cpp: *config
          B/model.cfg: *modelcfg
          B/anims/walk.rtm: {rtm: {}}
        expect: {path: 'A\$PBOPREFIX$', at: "B/$PBOPREFIX$"}
