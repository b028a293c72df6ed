<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1" language="de_DE">
  <context>
    <name>App::Property</name>
    <message>
      <source>A preset (EN 10025 steels, EN AW-6061 T6) or custom</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>E in MPa (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>G in MPa (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>kg/m^3 (0: the preset's; custom: 0 is weightless)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>fy in MPa (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Supported node numbers (N0000 = 0); empty: every boundary node</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Add the members' weight</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Vertical load in kN/m^2 on the surface, a third of each triangle per corner</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Pressure normal to the surface in kN/m^2 (wind: q_p x c_pe, EN 1991-1-4): positive presses on the upper side, negative lifts</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Point loads</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Snow load s in kN/m^2 on plan (EN 1991-1-3: mu_i C_e C_t s_k), a third of each triangle's plan area per corner</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Uniform temperature change of the members in K (+ warmer, - colder)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Linear thermal expansion in 1/K (0: the preset's, 12e-6 steel, 23e-6 aluminium; custom: steel's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>combinations load_factor: every load times this (1.5: EN 1990 variable actions)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>load_factor: one combination, every load times LoadFactor; EN1990: 6.10 with each variable action leading, and the characteristic SLS (6.14b)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: the area load and the snow on half the span too (their asymmetric cases)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: partial factor of the permanent action, unfavourable (Table A1.2(B))</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: partial factor of the permanent action where it is favourable (wind, temperature, uplift)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: partial factor of the variable actions</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: psi_0 of the imposed load (roofs, category H: 0; Table A1.1)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: psi_0 of the snow (sites up to 1000 m: 0.5)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: psi_0 of the wind</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN1990: psi_0 of the temperature</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Serviceability: the deflection under the characteristic (SLS) combinations is limited to span / this; span: the supports' larger extent along x or y</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Buckling length / member length</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Partial factor of the cross-section resistance (EN 1993-1-1 6.1, recommended 1.0)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Partial factor of the member buckling resistance (EN 1993-1-1 6.1, recommended 1.0)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Linear buckling: the critical load factor of the design loads (EN 1993-1-1 5.2.1); a warning below 10, a louder one below 3</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>OMP_NUM_THREADS of ccx (solver calculix)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>run: the saved document also holds a FEM Analysis of this check (tw.make_fem_analysis, Send to FEM); rigid joints only</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>one loop of 3 to 8 sides</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>two closed rings</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>quads split by one diagonal</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the paper's checkerboard lattice of diamonds</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>quads split by diagonals that alternate direction cell by cell, like a checkerboard</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>rings and meridians (annulus only)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the four-sided patches</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the grid, diamond or grid-alternating lattice clipped at the outline (always for 3 or 5 to 8 sides; needs a spacing)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the Coons patch of the sides</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the paper's S = 0: every inner vertex at the origin</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the paper's flow towards a minimal surface</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>remesh onto a given surface (paper section 5)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>flow and redistribution together (the paper)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the flow on a refined patch, then static remeshing of the truss patch onto it</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>no tangential redistribution</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>equal lengths along each curve (eq. 6)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the prescribed member length (eq. 7)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the prescribed member length (eq. 7) set to the mean member length of the curve network on the Coons start</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Newton on the area, stops by itself</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the paper's mean curvature flow in time</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>lengths in mm</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>lengths in cm</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>lengths in m</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>round hollow section</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>solid round bar</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>all six degrees of freedom held</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>translations held</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>a 3-D frame</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>an axial-only truss (warns when nearly a mechanism)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the built-in solver</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>ccx (must be installed)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN 10219 tubes: buckling curve c</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN 10210 tubes: buckling curve a (a0 from fy 460 MPa)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>the larger of buckling_factor x member length and the global buckling mode's length pi sqrt(E I / (alpha_cr |N|)) (EN 1993-1-1 5.2.2(8))</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>buckling_factor x member length only</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Refinement of the flow phase (two-phase, static)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time step tau (dimensionless: geometry scaled to unit size)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time steps at most (Newton iterations for mode none); 0 in a document: the start as it is</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Stop when the relative change of area and of lengths per step is below it (0: run all steps); mode none with MinimalSurface newton: when the area the next Newton step would gain, relative, is below it (0: 1e-12)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Redistribution speed omega (dimensionless)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Target member length (mode length)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Outer diameter of the members</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Wall thickness of a tube</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Diameter of the node spheres</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Members closer in length than this share a cut-list group</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Sketches, Draft wires, Part edges or sub-edges forming the boundary</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>x(t) of each formula side (plain arithmetic in t: + - * / ^, sin, cos, pi, ...)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>y(t) of each formula side</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>z(t) of each formula side</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Parameter range of each formula side: start, end, start, end, ...</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Millimetres per formula unit (1000 when the formulas are in metres)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Corner vertices (0-based, in loop order, 0 = the first linked edge's start) where one closed loop is split into 3 to 8 sides; empty: its sharp turns</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Sides to split one closed loop into at its sharpest turns, or equal arcs from its sharpest turn when it is smooth (3 to 8; 1: one loop with no corners; 0: one side per sharp turn, four equal arcs for a smooth loop)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Which side is side 1 (0-based: linked pieces first, then formula sides)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Run a disk's loop the other way: side 1 keeps its place, reversed, and the side before it becomes side 2</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest gap between joined ends; 0: 1e-6 of the boundary's size</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest distance between an edge and its sampled polyline; 0: automatic</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Sampled points of the polyline sides, concatenated (document coordinates)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Start of each polyline side in SidePoints, then the end</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>For each side in order: a formula (else a polyline of SidePoints)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>For each side: which formula or polyline</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>For each side: the formula run backwards</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>For each side: cut at equal arcs of a smooth loop</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Where each side came from</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Number of sides (rings)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Total length of the loop(s)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The corners between the sides, in loop order</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The phases of a two-phase solve, in order</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Steps (Newton iterations) of each phase</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solver time of each phase in seconds</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The tolerance stopped the phase</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Vertices of the first phase's refined patch</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The Patch to evolve</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The CurveNetwork to redistribute along (none needed for mode none)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The Patch whose curve families to use</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Families to redistribute along: rows, columns, diagonals, antidiagonals, boundary (grid/diamond); rings, meridians, boundary (annulus)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Curves in the network</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Curve nodes (a crossing counts once per curve)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The Boundary to triangulate</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cells across, between sides 1 and 3 (annulus: around)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cells along sides 1 and 3 (annulus: across)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Member length that sets the cells instead of DivisionsU/V (0: use the divisions); a disk of 3 or 5 to 8 sides needs it</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Vertices of the patch mesh</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Triangles of the patch mesh</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Edges (truss members)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The curve families this pattern offers</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The surface to remesh: a Part object (optionally one Face) or a Mesh</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Truss cells across (between sides 1 and 3)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Truss cells along sides 1 and 3</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Curve families to redistribute along (those of the pattern)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cells per parameter direction of a face's reference triangulation</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Evolved vertices, exact doubles in the object's own coordinates</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Area of the evolved surface</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time steps the solver took</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solver time in seconds</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The tolerance stopped the solver</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>How many times the solver ran</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>What the run missed (lengths not reached, ...)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Shortest member (mesh edge)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Longest member</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Mean member length</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Curve families, in order</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Members whose length the method sets, per family</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Shortest of them (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Longest of them (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Their mean (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest relative deviation from the target (or the curve's mean)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The member length the mode prescribed (the Length, or the one the start gave); 0: none</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest distance of a vertex from the reference surface (static, two-phase)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Fingerprint of the solver's inputs (unchanged: no rerun)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The Truss to check</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The Spreadsheet filled with one row per member</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest node displacement</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest member utilisation (EN 1993-1-1 6.2, 6.3.3: 6.61, 6.62)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Members with utilisation &gt; 1</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Total vertical load (kN)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Total vertical reaction (kN)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>alpha_cr of the design loads, linear buckling (0: not analysed, or nothing in compression)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Largest |axial force| (kN)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>solver calculix: largest axial difference to the frame / largest axial force</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Per member, tension positive (kN)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Per member</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The ULS combination of the largest utilisation (the results above are the envelope of the ULS combinations)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Per load combination: its name, largest utilisation, deflection (mm) and critical load factor</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>What the check warns about</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The FormFinding or Remesh result (or any mesh) to build the truss on</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Add the node spheres to the shape</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Members (mesh edges)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Nodes (mesh vertices)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cut-list groups</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Nominal cut length of each group (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Members in each group</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>Truss</name>
    <message>
      <source>{}

Unavailable until the input is fixed and recomputed: {}</source>
      <translation>{}

Nicht verfügbar, bis die Eingabe korrigiert und neu berechnet ist: {}</translation>
    </message>
    <message>
      <source>Economy</source>
      <translation>Ökonomie</translation>
    </message>
    <message>
      <source>Move {} from {} onto the Economy? Its cut list then shows the economy's groups.</source>
      <translation>{} von {} auf die Ökonomie verschieben? Ihre Zuschnittliste zeigt dann deren Gruppen.</translation>
    </message>
    <message>
      <source>Export truss to STEP</source>
      <translation>Fachwerk als STEP exportieren</translation>
    </message>
    <message>
      <source>STEP (*.step *.stp)</source>
      <translation>STEP (*.step *.stp)</translation>
    </message>
    <message>
      <source>Export truss to IFC</source>
      <translation>Fachwerk als IFC exportieren</translation>
    </message>
    <message>
      <source>IFC (*.ifc)</source>
      <translation>IFC (*.ifc)</translation>
    </message>
    <message>
      <source>Export cut list</source>
      <translation>Zuschnittliste exportieren</translation>
    </message>
    <message>
      <source>CSV (*.csv)</source>
      <translation>CSV (*.csv)</translation>
    </message>
    <message>
      <source>Group</source>
      <translation>Gruppe</translation>
    </message>
    <message>
      <source>Length</source>
      <translation>Länge</translation>
    </message>
    <message>
      <source>Count</source>
      <translation>Anzahl</translation>
    </message>
    <message>
      <source>The colours of the cut-list groups; select a group to select its members</source>
      <translation>Die Farben der Zuschnittgruppen; eine Gruppe wählen wählt ihre Stäbe</translation>
    </message>
    <message>
      <source>nodes</source>
      <translation>Knoten</translation>
    </message>
    <message>
      <source>Members by utilisation</source>
      <translation>Stäbe nach Ausnutzung</translation>
    </message>
    <message>
      <source>This outline is one loop: it always takes the lattice clipped at the outline</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>This smooth loop, laid out by spacing, always takes the lattice clipped at the outline</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>This outline has {} sides: it always takes the lattice clipped at the outline</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Not used: this outline is laid out by Member spacing</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Corners apply when the linked edges join into one closed loop of at least 3 vertices</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The checked vertices are the corners ({} sides); Sides is not used</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Automatic: Sides decides the corners (checked: where they are now); check vertices to choose them</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solving {}</source>
      <translation>Berechne {}</translation>
    </message>
    <message>
      <source>Cancel</source>
      <translation>Abbrechen</translation>
    </message>
    <message>
      <source>Truss solve</source>
      <translation>Fachwerk-Berechnung</translation>
    </message>
    <message>
      <source>Cancelled by the user: {} keeps its last result</source>
      <translation>Vom Benutzer abgebrochen: {} behält sein letztes Ergebnis</translation>
    </message>
    <message>
      <source>the {} panel</source>
      <translation>das Panel {}</translation>
    </message>
    <message>
      <source>another task panel</source>
      <translation>ein anderes Aufgabenpanel</translation>
    </message>
    <message>
      <source>{}: {} is open; close it with OK or Cancel first</source>
      <translation>{}: {} ist offen; zuerst mit OK oder Abbrechen schließen</translation>
    </message>
    <message>
      <source>Edit {}</source>
      <translation>{} bearbeiten</translation>
    </message>
    <message>
      <source>Recompute with these values; the panel stays open and Cancel still restores what was there before it opened</source>
      <translation>Mit diesen Werten neu berechnen; das Panel bleibt offen, und Abbrechen stellt weiterhin den Zustand vor dem Öffnen wieder her</translation>
    </message>
  </context>
  <context>
    <name>TrussBoundaryPanel</name>
    <message>
      <source>Boundary</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Sides</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Topology</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>disk: one loop (of 3 to 8 sides, or one smooth loop); annulus: two closed rings</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>How one closed loop (a circle, an ellipse, a closed sketch) is cut into sides: 0 automatic (one side per sharp turn; four equal arcs for a smooth loop), 1 one loop with no corners (laid out by member spacing), 3 to 8 that many sides at the sharpest turns (equal arcs for a smooth loop).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>0: automatic</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>First side</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Which piece is side 1 (0-based, in the order the pieces were linked); side 1 and 3 bound the DivisionsU cells, DivisionsV cells run along them. The 3D view numbers the sides.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Reverse the loop</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Run the loop the other way: side 1 keeps its place, reversed, and the side before it becomes side 2 (the U and V directions and the surface's normal follow).</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Corners</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The vertices of the loop the linked edges join into (0: the first linked edge's start); the checked vertices are the corners between the sides.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Check the vertices where one side ends and the next begins (3 to 8 of them)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Automatic</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Clear the chosen corners: Sides decides them again</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Apply rebuilds the boundary and what follows; Cancel restores.</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussFormFindingPanel</name>
    <message>
      <source>Form finding</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Model</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>mean-curvature: the flow; static: remeshing onto the refined flow</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Method</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>coupled (the paper) or two-phase (flow on a refined patch, then static remeshing)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Refinement</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Refinement of the flow phase (two-phase)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solver</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Redistribution</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>none; uniform (eq. 6); length: members of the prescribed length (eq. 7)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Omega</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Redistribution speed (dimensionless)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Target length</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Member length to reach (mode length)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>mm</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time step</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Dimensionless: the geometry is scaled to unit size</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Steps</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time steps at most</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Tolerance</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Stop when the relative change per step is below it (0: all steps)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Apply recomputes; Cancel restores the previous parameters and result.</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussNetworkPanel</name>
    <message>
      <source>Curve network</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Curve families</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Families</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The families whose members are redistributed</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Apply recomputes the network and everything built on it.</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussPatchPanel</name>
    <message>
      <source>Patch</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Triangulation</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Pattern</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>grid, diamond (the paper's lattice) or annulus</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Divisions U</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cells between sides 1 and 3 (annulus: around)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Divisions V</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cells along sides 1 and 3 (annulus: across)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Initial surface</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>coons patch or the paper's S = 0</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Member spacing</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Member length that sets the cells instead of the divisions (0: use the divisions); an outline of 3 or 5 to 8 sides, or one loop, needs it</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>mm</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Lattice</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>structured (four sides) or clipped at the outline (any 3 to 8 sides)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Apply recomputes the patch and everything built on it.</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussPreferences</name>
    <message>
      <source>Truss</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>New trusses</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Profile</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>tube</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>rod</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Member diameter (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Tube wall (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Node diameter (mm)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solver</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Stop tolerance (0: all steps)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Show a dialog when a command fails (the Report view always says why)</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussRemeshPanel</name>
    <message>
      <source>Static remeshing</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Truss mesh</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Pattern</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>grid or diamond</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Divisions U</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Truss cells across (between sides 1 and 3)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Divisions V</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Truss cells along sides 1 and 3</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Families</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The curve families whose members are redistributed</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Reference cells</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Cells per parameter direction of a face's reference triangulation</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solver</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Redistribution</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>none; uniform (eq. 6); length: members of the prescribed length (eq. 7)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Omega</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Redistribution speed (dimensionless)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Target length</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Member length to reach (mode length)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>mm</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time step</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Dimensionless: the geometry is scaled to unit size</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Steps</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Time steps at most</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Tolerance</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Stop when the relative change per step is below it (0: all steps)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Apply recomputes; Cancel restores the previous parameters and result.</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussStructuralCheckPanel</name>
    <message>
      <source>Structural check</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Loads</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Self weight</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Add the members' weight (density x g x area x length)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Area load</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Vertical load on the surface, a third of each triangle to each corner</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source> kN/m²</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Pressure</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Normal to the surface (wind: q_p × c_pe); positive presses on the upper side, negative lifts</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Load factor</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Every load times this (1.35 / 1.5: EN 1990)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Supports and joints</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Supports</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>fixed: all six dofs held; pinned: translations held (the boundary nodes, or SupportNodes)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Joints</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>rigid: a 3-D frame; pinned: an axial-only truss (warns when nearly a mechanism)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Solver</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>frame: built in; calculix: ccx (must be installed)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Buckling length</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Buckling length / member length</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source> × L</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Linear buckling</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>The critical load factor of the design loads (EN 1993-1-1 5.2.1): a warning below 10, a louder one below 3</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Material</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Preset</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>EN 10025 steels S235/S275/S355, aluminium EN AW-6061 T6, or custom</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>E</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Young's modulus (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source> MPa</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>G</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Shear modulus (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Density</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>kg/m³ (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source> kg/m³</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>fy</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Yield strength (0: the preset's)</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Supports from selection</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Pick node vertices in the 3D view (Ctrl-click for several), then press: they become the supports (SupportNodes). With none selected, the supports go back to the boundary nodes.</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Members coloured by utilisation</source>
      <translation type="unfinished" />
    </message>
    <message>
      <source>Apply recomputes the check; Cancel restores.</source>
      <translation type="unfinished" />
    </message>
  </context>
  <context>
    <name>TrussTrussPanel</name>
    <message>
      <source>Truss</source>
      <translation>Fachwerk</translation>
    </message>
    <message>
      <source>Members</source>
      <translation>Stäbe</translation>
    </message>
    <message>
      <source>Profile</source>
      <translation>Profil</translation>
    </message>
    <message>
      <source>tube or solid rod</source>
      <translation>Rohr oder Vollstab</translation>
    </message>
    <message>
      <source>Diameter</source>
      <translation>Durchmesser</translation>
    </message>
    <message>
      <source>Outer diameter of the members</source>
      <translation>Außendurchmesser der Stäbe</translation>
    </message>
    <message>
      <source>mm</source>
      <translation>mm</translation>
    </message>
    <message>
      <source>Wall</source>
      <translation>Wand</translation>
    </message>
    <message>
      <source>Wall thickness of a tube</source>
      <translation>Wandstärke eines Rohrs</translation>
    </message>
    <message>
      <source>Nodes and cut list</source>
      <translation>Knoten und Zuschnittliste</translation>
    </message>
    <message>
      <source>Node diameter</source>
      <translation>Knotendurchmesser</translation>
    </message>
    <message>
      <source>Diameter of the node spheres</source>
      <translation>Durchmesser der Knotenkugeln</translation>
    </message>
    <message>
      <source>Group tolerance</source>
      <translation>Gruppentoleranz</translation>
    </message>
    <message>
      <source>Members closer than this share a cut-list group</source>
      <translation>Stäbe, deren Längen näher beieinander liegen, teilen eine Zuschnittgruppe</translation>
    </message>
    <message>
      <source>Apply recomputes the solids and the cut list; Cancel restores.</source>
      <translation>Anwenden berechnet die Körper und die Zuschnittliste neu; Abbrechen stellt wieder her.</translation>
    </message>
  </context>
  <context>
    <name>Truss_Boundary</name>
    <message>
      <source>Boundary</source>
      <translation>Rand</translation>
    </message>
    <message>
      <source>Boundary loop from the selected edges, sketches, wires or curves</source>
      <translation>Randschleife aus den gewählten Kanten, Skizzen, Linienzügen oder Kurven</translation>
    </message>
  </context>
  <context>
    <name>Truss_Economy</name>
    <message>
      <source>Economy</source>
      <translation>Ökonomie</translation>
    </message>
    <message>
      <source>Fewer cut lengths: the selected form-finding or remeshing result's nodes moved so that every member is within a shop tolerance of as few lengths as possible</source>
      <translation>Weniger Zuschnittlängen: die Knoten des gewählten Formfindungs- oder Neuvernetzungsergebnisses werden so verschoben, dass jeder Stab innerhalb einer Werkstatttoleranz von möglichst wenigen Längen liegt</translation>
    </message>
  </context>
  <context>
    <name>Truss_Edit</name>
    <message>
      <source>Edit parameters</source>
      <translation>Parameter bearbeiten</translation>
    </message>
    <message>
      <source>Edit the parameters of the selected Truss object in a task panel</source>
      <translation>Die Parameter des gewählten Truss-Objekts in einem Aufgabenpanel bearbeiten</translation>
    </message>
  </context>
  <context>
    <name>Truss_ExportCutList</name>
    <message>
      <source>Export cut list</source>
      <translation>Zuschnittliste exportieren</translation>
    </message>
    <message>
      <source>CSV cut list of the selected truss, members grouped by length</source>
      <translation>CSV-Zuschnittliste des gewählten Fachwerks, Stäbe nach Länge gruppiert</translation>
    </message>
  </context>
  <context>
    <name>Truss_ExportIfc</name>
    <message>
      <source>Export IFC</source>
      <translation>IFC exportieren</translation>
    </message>
    <message>
      <source>IFC4 file of the selected truss: members typed by cut-list group, nodes, properties and forces</source>
      <translation>IFC4-Datei des gewählten Fachwerks: Stäbe typisiert nach Zuschnittgruppe, Knoten, Eigenschaften und Kräfte</translation>
    </message>
  </context>
  <context>
    <name>Truss_ExportStep</name>
    <message>
      <source>Export STEP</source>
      <translation>STEP exportieren</translation>
    </message>
    <message>
      <source>STEP file of the selected truss: one part per cut-list group, named instances</source>
      <translation>STEP-Datei des gewählten Fachwerks: ein Teil je Zuschnittgruppe, benannte Instanzen</translation>
    </message>
  </context>
  <context>
    <name>Truss_FormFinding</name>
    <message>
      <source>Form finding</source>
      <translation>Formfindung</translation>
    </message>
    <message>
      <source>Mean curvature flow with length-oriented redistribution on the selected curve network (and patch); a patch alone: the flow without redistribution</source>
      <translation>Fluss nach mittlerer Krümmung mit längenorientierter Umverteilung auf dem gewählten Kurvennetz (und Patch); ein Patch allein: der Fluss ohne Umverteilung</translation>
    </message>
  </context>
  <context>
    <name>Truss_Help</name>
    <message>
      <source>TrussWorkbench documentation</source>
      <translation>TrussWorkbench-Dokumentation</translation>
    </message>
    <message>
      <source>The TrussWorkbench user guide: commands, panels, what a designer sees, scripts</source>
      <translation>Das Benutzerhandbuch der TrussWorkbench: Befehle, Panels, was ein Planer sieht, Skripte</translation>
    </message>
  </context>
  <context>
    <name>Truss_Network</name>
    <message>
      <source>Curve network</source>
      <translation>Kurvennetz</translation>
    </message>
    <message>
      <source>Network of mesh curves of the selected patch whose members are redistributed</source>
      <translation>Netz von Netzkurven des gewählten Patches, deren Stäbe umverteilt werden</translation>
    </message>
  </context>
  <context>
    <name>Truss_Patch</name>
    <message>
      <source>Patch</source>
      <translation>Patch</translation>
    </message>
    <message>
      <source>Structured triangulation spanning the selected boundary (grid or diamond)</source>
      <translation>Strukturierte Triangulierung über dem gewählten Rand (Raster oder Raute)</translation>
    </message>
  </context>
  <context>
    <name>Truss_Remesh</name>
    <message>
      <source>Static remeshing</source>
      <translation>Statische Neuvernetzung</translation>
    </message>
    <message>
      <source>Length-oriented remeshing of the selected face, mesh or form-finding result, projected onto it</source>
      <translation>Längenorientierte Neuvernetzung der gewählten Fläche, des Netzes oder Formfindungsergebnisses, darauf projiziert</translation>
    </message>
  </context>
  <context>
    <name>Truss_SendToFem</name>
    <message>
      <source>Send to FEM</source>
      <translation>An FEM übergeben</translation>
    </message>
    <message>
      <source>FEM Analysis of the selected structural check in FreeCAD's FEM workbench: beam mesh, tube section, material, supports, the check's loads and a CalculiX solver (rigid joints)</source>
      <translation>FEM-Analyse des gewählten Tragwerksnachweises im FEM-Arbeitsbereich von FreeCAD: Balkennetz, Rohrquerschnitt, Werkstoff, Lager, die Lasten des Nachweises und ein CalculiX-Löser (biegesteife Knoten)</translation>
    </message>
  </context>
  <context>
    <name>Truss_StructuralCheck</name>
    <message>
      <source>Structural check</source>
      <translation>Tragwerksnachweis</translation>
    </message>
    <message>
      <source>Member forces, utilisation (EN 1993-1-1) and deflection of the selected truss under self weight and loads; members coloured by utilisation</source>
      <translation>Stabkräfte, Ausnutzung (EN 1993-1-1) und Verformung des gewählten Fachwerks unter Eigengewicht und Lasten; Stäbe nach Ausnutzung eingefärbt</translation>
    </message>
  </context>
  <context>
    <name>Truss_Truss</name>
    <message>
      <source>Truss</source>
      <translation>Fachwerk</translation>
    </message>
    <message>
      <source>Struts and nodes on the selected form-finding or remeshing result</source>
      <translation>Stäbe und Knoten auf dem gewählten Formfindungs- oder Neuvernetzungsergebnis</translation>
    </message>
  </context>
  <context>
    <name>Workbench</name>
    <message>
      <source>Truss</source>
      <translation>Fachwerk</translation>
    </message>
    <message>
      <source>Truss structures with equal members: form finding by mean curvature flow, length-oriented remeshing, struts, nodes, cut list and STEP</source>
      <translation>Fachwerke mit gleichen Stäben: Formfindung durch Fluss nach mittlerer Krümmung, längenorientierte Neuvernetzung, Stäbe, Knoten, Zuschnittliste und STEP</translation>
    </message>
    <message>
      <source>&amp;Truss</source>
      <translation>&amp;Fachwerk</translation>
    </message>
  </context>
</TS>
