"""The slides of the lecture, by their French titles as printed (../shared/lecture/).

Each must head a section (a Markdown heading) of its part's notebooks; the English title
stands beside it in the heading. Untitled slides are listed by the words they open with.
"""

PART1 = [  # solutions/rotations/: "Rotations en 3D" to "Utilisation de la relation (11)"
    "Objectifs de la séance de cours",
    "Rotations en 3D",
    "Introduction générale",
    "Matrice des Cosinus directeurs",
    "Transformation passive",
    "Calcul de la matrice de rotation autour de l'axe Z",
    "Rotations around x,y,z",
    "Exercice 3.1",
    "Rotations successives",
    "Exercice 3.2",
    "Exercice 3.3",
    "Rotation autour d'axes liés au corps",
    "Exercice 3.4",
    "Passage Axe/Angle => Matrice de cos. dir.",
    "Passage Matrice de cos. dir. => Axe/Angle",
    "Application de (11) à l'ex. 3.2",
    "Utilisation de la relation (11)",
]

PART2 = [  # solutions/quaternions/: "Solution: Quaternions!" to "Polar and Axial Vectors"
    "Solution: Quaternions!",
    "Les quaternions sont une généralisation des nombres complexes",
    "Partie réelle, parties imaginaires",
    "Parties imaginaires",
    "Comment la rotation est-elle exprimée dans le quaternion?",
    "Angle de rotation",
    "Angle et quaternions",
    "Rotations combinées",
    "Exercice 3.5",
    "Passage entre quaternions et matrice des cosinus directeurs",
    "Effort de calcul",
    "Matrices homogènes 3D",
    "Mouvement général 3D: Vis",
    "Polar and Axial Vectors",
]

PART3: list[str] = []  # solutions/kinematics/: beyond the slides (Euler angles, ω, integration)

ASSIGNMENTS = {"rotations": PART1, "quaternions": PART2, "kinematics": PART3}
